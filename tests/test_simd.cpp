// Every compiled SIMD target gives bit-identical results to the scalar target, kernel by kernel
// and end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "kernels/field_kernels.hpp"
#include "kernels/map_kernels.hpp"
#include "kernels/receptive_field.hpp"
#include "kernels/resample_kernels.hpp"
#include "kernels/simd.hpp"
#include "kernels/trail_kernels.hpp"
#include "pipeline/detector.hpp"
#include "tests/test_maps.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

// Runs fn once per available target and once on the scalar target; fn returns the maps to compare.
template <typename Fn>
void expect_same_on_every_target(const Fn& fn) {
  const std::vector<simd::Target> targets = simd::available_targets();
  ASSERT_GE(targets.size(), 2u) << "no SIMD target compiled: nothing to compare";
  simd::force_target(simd::scalar_target().bits);
  const std::vector<cv::Mat> expected = fn();
  for (const simd::Target& target : targets) {
    simd::force_target(target.bits);
    ASSERT_EQ(simd::active_target().name, target.name);
    const std::vector<cv::Mat> actual = fn();
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i)
      EXPECT_EQ(testing_maps::count_different_bits(actual[i], expected[i]), 0)
          << "target " << target.name << ", map " << i;
  }
  simd::force_target(0);
}

TEST(Simd, ScalarTargetIsAvailableAndMoreThanOneTargetIsCompiled) {
  const auto targets = simd::available_targets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.back().name, simd::scalar_target().name);
  EXPECT_GE(targets.size(), 2u) << "no SIMD target compiled: dispatch untested";
}

TEST(Simd, MapKernelsAreBitIdenticalAcrossTargets) {
  // Odd widths exercise the single-lane tails.
  cv::Mat bgr(37, 53, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const cv::Mat a = testing_maps::noise(53, 37, 1), b = testing_maps::noise(53, 37, 2) * 3 - 1;
  expect_same_on_every_target([&] {
    cv::Mat i(37, 53, CV_32F), rg(37, 53, CV_32F), by(37, 53, CV_32F), cs(37, 53, CV_32F);
    for (int y = 0; y < 37; ++y)
      kernels::itti_channels(bgr.ptr<std::uint8_t>(y), 53, 0.05f, i.ptr<float>(y), rg.ptr<float>(y),
                             by.ptr<float>(y));
    cv::Mat extremes(1, 2, CV_32F, cv::Scalar(0));
    float& lo = extremes.at<float>(0);
    float& hi = extremes.at<float>(1);
    lo = INFINITY;
    hi = -INFINITY;
    for (int y = 0; y < 37; ++y)
      kernels::centre_surround(a.ptr<float>(y), b.ptr<float>(y), -1.0f, cs.ptr<float>(y), 53, lo,
                               hi);
    cv::Mat norm = b.clone(), acc = a.clone(), clamp(37, 53, CV_32F), avg(37, 53, CV_32F);
    kernels::minmax_normalise(span(norm));
    kernels::accumulate_scaled(view(b), 0.7f, span(acc));
    kernels::clamp01(view(b), span(clamp));
    kernels::average(view(a), view(b), span(avg));
    cv::Mat grey(37, 53, CV_32F), square(37, 53, CV_32F);
    for (int y = 0; y < 37; ++y)
      kernels::grey_and_square(bgr.ptr<std::uint8_t>(y), 53, grey.ptr<float>(y),
                               square.ptr<float>(y));
    cv::Mat sums(1, 1, CV_32F,
                 cv::Scalar(kernels::max_channel_sum(bgr.ptr<std::uint8_t>(), 37 * 53)));
    cv::Mat weight(1, 1, CV_32F, cv::Scalar(kernels::itti_weight(view(norm), 0.1f)));
    return std::vector<cv::Mat>{i,     rg,  by,   cs,     extremes, norm,  acc,
                                clamp, avg, grey, square, sums,     weight};
  });
}

TEST(Simd, FieldKernelsAreBitIdenticalAcrossTargets) {
  // 133 columns: the convolution's four-vector blocks, single vectors and single lanes all run,
  // on every vector width up to 16 lanes.
  const cv::Mat f = testing_maps::noise(133, 45, 3), s = testing_maps::noise(133, 45, 4);
  expect_same_on_every_target([&] {
    kernels::ConvolutionScratch scratch(133, 45, 27);
    cv::Mat e(45, 133, CV_32F), inh(45, 133, CV_32F), u = f.clone();
    kernels::separable_convolve(view(f), kernels::gaussian_taps(2.5f), scratch, span(e));
    kernels::separable_convolve(view(f), kernels::gaussian_taps(9.0f), scratch, span(inh));
    kernels::euler_step(span(u), view(e), view(inh), view(s),
                        {0.15f, 1.0f, 1.2f, 1.5f, 5.0f, -0.2f});
    cv::Mat source(2, 133, CV_64F);  // the warp's source coordinates of row 17
    kernels::project_row(cv::Matx33d(1.01, 0.02, -3.5, -0.015, 0.99, 2.25, 1e-4, -2e-4, 1), 17, 133,
                         source.ptr<double>(0), source.ptr<double>(1));
    return std::vector<cv::Mat>{e, inh, u, source};
  });
}

// Itti's intensity, (b + g + r) / 765: bit for bit the quotient for every channel sum 0..765 on
// every target (the kernel multiplies by the reciprocal instead of dividing).
TEST(Simd, IttiIntensityIsTheQuotientOfEveryChannelSumOnEveryTarget) {
  std::vector<std::uint8_t> bgr;
  for (int sum = 0; sum <= 765; ++sum) {
    const int b = std::min(sum, 255), g = std::min(sum - b, 255);
    bgr.insert(bgr.end(), {static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g),
                           static_cast<std::uint8_t>(sum - b - g)});
  }
  const int n = static_cast<int>(bgr.size() / 3);
  expect_same_on_every_target([&] {
    cv::Mat intensity(1, n, CV_32F), rg(1, n, CV_32F), by(1, n, CV_32F);
    kernels::itti_channels(bgr.data(), n, 0.05f, intensity.ptr<float>(), rg.ptr<float>(),
                           by.ptr<float>());
    for (int sum = 0; sum < n; ++sum)
      EXPECT_EQ(intensity.at<float>(sum), static_cast<float>(sum) / 765.0f)
          << "sum " << sum << ", " << simd::active_target().name;
    return std::vector<cv::Mat>{intensity, rg, by};
  });
}

// The creation window's max (the swarm's hot loop): equal to a plain scan on every target, for
// widths below, at and above each vector width.
TEST(Simd, RectangleMaxEqualsAPlainScanOnEveryTarget) {
  const cv::Mat m = testing_maps::noise(61, 45, 11);
  const MapView v = view(m);
  expect_same_on_every_target([&] {
    std::vector<float> maxima;
    for (int width : {1, 3, 7, 8, 9, 16, 17, 33, 61}) {
      const int x0 = (61 - width) / 2, y0 = 20, y1 = 26;
      float plain = 0;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x < x0 + width; ++x) plain = std::max(plain, v.at(x, y));
      const float simd = kernels::rectangle_max(v, x0, x0 + width - 1, y0, y1);
      EXPECT_EQ(simd, plain) << "width " << width << ", " << simd::active_target().name;
      maxima.push_back(simd);
    }
    return std::vector<cv::Mat>{cv::Mat(maxima, true)};
  });
}

// Shi-Tomasi's response of a row: on every target, bit for bit the plain loops' (the sums in
// row then column order, then the eigenvalue), and their largest value.
TEST(Simd, MinEigenvalueRowEqualsPlainLoopsOnEveryTarget) {
  const cv::Mat gx = testing_maps::noise(45, 3, 21), gy = testing_maps::noise(45, 3, 22);
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    for (int n : {1, 7, 16, 17, 43}) {
      const float* dx[3] = {gx.ptr<float>(0) + 1, gx.ptr<float>(1) + 1, gx.ptr<float>(2) + 1};
      const float* dy[3] = {gy.ptr<float>(0) + 1, gy.ptr<float>(1) + 1, gy.ptr<float>(2) + 1};
      std::vector<float> score(n);
      const float best = kernels::min_eigenvalue_row(dx, dy, n, score.data());
      float plain_best = 0;
      for (int i = 0; i < n; ++i) {
        float xx = 0, xy = 0, yy = 0;
        for (int j = 0; j < 3; ++j)
          for (int k = -1; k <= 1; ++k) {
            const float a = dx[j][i + k], b = dy[j][i + k];
            xx += a * a;
            xy += a * b;
            yy += b * b;
          }
        const float half_difference = 0.5f * (xx - yy);
        const float plain =
            0.5f * (xx + yy) - std::sqrt(half_difference * half_difference + xy * xy);
        EXPECT_EQ(score[i], plain)
            << "n " << n << ", pixel " << i << ", " << simd::active_target().name;
        plain_best = std::max(plain_best, plain);
      }
      EXPECT_EQ(best, plain_best) << "n " << n;
      out.push_back(cv::Mat(score, true));
    }
    return out;
  });
}

// The trail model's cue bytes of a row: on every target, bit for bit the plain loop it replaced
// in TrailCues::compute, for rows of 1, 2 and more pixels (the edge pixels repeat).
// The trail model's shape score: on every target, bit for bit the plain loop over the rows
// (span_sum of each row's span, added in row order), for shapes inside the map, past either edge,
// reversed (no span), with their apex above the map and bent either way, on prefix rows of
// evidence of both signs.
TEST(Simd, ShapeSumEqualsThePlainLoopOnEveryTarget) {
  const int w = 37, h = 29;
  const cv::Mat evidence = testing_maps::noise(w, h, 44) * 8.0f - 4.0f;
  std::vector<float> prefix(static_cast<std::size_t>(w + 1) * h);
  kernels::row_prefix_sums(view(evidence), prefix.data());
  const kernels::TrailShape shapes[] = {
      {18.5f, 9.0f, 20.0f, 10.0f, 2.0f, 0.0f},    {5.0f, 14.0f, 30.0f, 3.5f, 1.0f, 4.0f},
      {-6.0f, 10.0f, 44.0f, -20.0f, 6.0f, -9.0f}, {36.9f, 0.4f, 0.1f, 27.5f, 0.3f, 2.5f},
      {18.0f, -3.0f, 18.0f, 12.0f, -1.0f, 0.0f},  {18.0f, 55.0f, 18.0f, 0.0f, 55.0f, 0.0f},
      {0.0f, 0.0f, 37.0f, 14.25f, 37.0f, 1.0f}};
  auto plain = [&](const kernels::TrailShape& s, int top) {
    float total = 0;
    for (int y = top; y < h; ++y) {
      const float t = (static_cast<float>(h) - (static_cast<float>(y) + 0.5f)) /
                      (static_cast<float>(h) - s.apex_y);
      const float centre = s.bottom_x + (s.apex_x - s.bottom_x) * t + 4 * s.bend * t * (1 - t);
      const float half = s.bottom_half_width + (s.apex_half_width - s.bottom_half_width) * t;
      total += kernels::span_sum(prefix.data() + static_cast<std::ptrdiff_t>(y) * (w + 1), w,
                                 centre - half, centre + half);
    }
    return total;
  };
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    for (const kernels::TrailShape& s : shapes)
      for (int top : {0, 1, 13, h - 1, h}) {
        const float ours = kernels::shape_sum(prefix.data(), w, h, top, s);
        const float expected = plain(s, top);
        EXPECT_EQ(std::memcmp(&ours, &expected, sizeof ours), 0)
            << ours << " against " << expected << ", top " << top << ", bottom_x " << s.bottom_x
            << ", " << simd::active_target().name;
        out.push_back(cv::Mat(1, 1, CV_32F, cv::Scalar(ours)));
      }
    return out;
  });
}

TEST(Simd, TrailCueRowEqualsThePlainLoopOnEveryTarget) {
  const int w = 163;
  // Grey levels 0-255 and squares either side of grey^2, so that variances are at every level
  // and some are negative (clamped to 0).
  const cv::Mat grey = testing_maps::noise(w, 3, 41) * 255.0f;
  const cv::Mat spread = testing_maps::noise(w, 1, 42) * 3000.0f - 500.0f;
  cv::Mat square(1, w, CV_32F);
  for (int x = 0; x < w; ++x)
    square.at<float>(x) = grey.at<float>(1, x) * grey.at<float>(1, x) + spread.at<float>(x);
  const cv::Mat bgr = testing_maps::textured_bgr(w, 1, 43);
  cv::Mat bins(1, w, CV_8U);
  for (int x = 0; x < w; ++x) bins.at<std::uint8_t>(x) = static_cast<std::uint8_t>(x * 7);
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    for (int n : {1, 2, 3, 17, w}) {
      const float *above = grey.ptr<float>(0), *row = grey.ptr<float>(1),
                  *below = grey.ptr<float>(2), *sq = square.ptr<float>();
      const std::uint8_t *colour = bgr.ptr<std::uint8_t>(), *bin = bins.ptr<std::uint8_t>();
      cv::Mat cues(1, n, CV_8UC4);
      kernels::trail_cue_row(row, above, below, sq, colour, bin, n, cues.ptr<std::uint8_t>());
      for (int x = 0; x < n; ++x) {
        const float variance = std::max(0.0f, sq[x] - row[x] * row[x]);
        const float dx = 0.5f * (row[std::min(n - 1, x + 1)] - row[std::max(0, x - 1)]);
        const float dy = 0.5f * (below[x] - above[x]);
        const std::uint8_t plain[4] = {
            bin[x],
            static_cast<std::uint8_t>(
                std::max({colour[3 * x], colour[3 * x + 1], colour[3 * x + 2]}) >> 5),
            static_cast<std::uint8_t>(kernels::log_level(std::sqrt(variance))),
            static_cast<std::uint8_t>(kernels::log_level(std::fabs(dx) + std::fabs(dy)))};
        for (int c = 0; c < 4; ++c)
          EXPECT_EQ(cues.ptr<std::uint8_t>()[4 * x + c], plain[c])
              << "n " << n << ", pixel " << x << ", cue " << c << ", "
              << simd::active_target().name;
      }
      out.push_back(cues);
    }
    return out;
  });
}

// The field's warp of a row: on every target, bit for bit the plain loop it replaced in
// NeuralField::warp, for points inside, on and outside the map's (-1, w) x (-1, h), and NaN.
TEST(Simd, WarpBilinearRowEqualsThePlainLoopOnEveryTarget) {
  const int w = 23, h = 17, n = 301;
  const cv::Mat src = testing_maps::noise(w, h, 51) * 2.0f - 0.5f;
  const cv::Mat spread = testing_maps::noise(n, 2, 52);
  std::vector<double> sx(n), sy(n);
  for (int i = 0; i < n; ++i) {
    sx[i] = -3 + (w + 6) * static_cast<double>(spread.at<float>(0, i));
    sy[i] = -3 + (h + 6) * static_cast<double>(spread.at<float>(1, i));
  }
  const double edges[] = {-1, -0.999, -0.5, 0, w - 1, w - 0.001, w, w + 0.5};
  for (int k = 0; k < 8; ++k) {
    sx[k] = edges[k];
    sy[8 + k] = edges[k] * h / w;
  }
  sx[20] = std::nan("");
  sy[21] = std::nan("");
  auto at = [&](int x, int y) {
    return x >= 0 && x < w && y >= 0 && y < h ? src.at<float>(y, x) : 0.0f;
  };
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    for (int count : {1, 3, 17, n}) {
      cv::Mat warped(1, count, CV_32F);
      kernels::warp_bilinear_row(view(src), sx.data(), sy.data(), count, warped.ptr<float>());
      for (int i = 0; i < count; ++i) {
        float plain = 0;
        if (sx[i] > -1 && sx[i] < w && sy[i] > -1 && sy[i] < h) {
          const int x0 = static_cast<int>(std::floor(sx[i])),
                    y0 = static_cast<int>(std::floor(sy[i]));
          const float fx = static_cast<float>(sx[i] - x0), fy = static_cast<float>(sy[i] - y0);
          const float top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
          const float bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
          plain = top + fy * (bottom - top);
        }
        EXPECT_EQ(std::memcmp(&warped.ptr<float>()[i], &plain, sizeof plain), 0)
            << "count " << count << ", point " << i << " (" << sx[i] << ", " << sy[i]
            << "): " << warped.ptr<float>()[i] << " against " << plain << ", "
            << simd::active_target().name;
      }
      out.push_back(warped);
    }
    return out;
  });
}

// Lucas-Kanade's window sums: on every target, the definition's 16 partial sums (element k into
// partial k mod 16, the partials then in order), bit for bit.
TEST(Simd, PartialDotsEqualTheirDefinitionOnEveryTarget) {
  const int n = 240;
  const cv::Mat values = testing_maps::noise(n, 4, 61) * 40.0f - 20.0f;
  const float *t = values.ptr<float>(0), *u = values.ptr<float>(1), *dx = values.ptr<float>(2),
              *dy = values.ptr<float>(3);
  auto definition = [&](auto term) {
    float partials[kernels::kPartialSums] = {}, sum = 0;
    for (int k = 0; k < n; ++k) partials[k % kernels::kPartialSums] += term(k);
    for (const float p : partials) sum += p;
    return sum;
  };
  const float dot = definition([&](int k) { return dx[k] * dy[k]; });
  const float along_x = definition([&](int k) { return (t[k] - u[k]) * dx[k]; });
  const float along_y = definition([&](int k) { return (t[k] - u[k]) * dy[k]; });
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    EXPECT_EQ(kernels::partial_dot(dx, dy, n), dot) << target.name;
    float x = 0, y = 0;
    kernels::partial_mismatch_dots(t, u, dx, dy, n, x, y);
    EXPECT_EQ(x, along_x) << target.name;
    EXPECT_EQ(y, along_y) << target.name;
  }
  simd::force_target(0);
}

// The local maxima of a row, both kinds (Itti's, strict before; the corners', at least equal to
// every neighbour): on every target, the plain definitions' positions, on values with plateaus.
// Rows shorter than every vector, of whole vectors, and with tails of every length.
TEST(Simd, LocalMaximaRowFindsThePlainDefinitionsMaximaOnEveryTarget) {
  const int w = 157;
  cv::Mat map = testing_maps::noise(w, 3, 71) * 4.0f;
  for (float& v : cv::Mat_<float>(map)) v = std::floor(v) / 4;  // plateaus and ties
  const float *above = map.ptr<float>(0), *row = map.ptr<float>(1), *below = map.ptr<float>(2);
  for (const int n : {1, 3, 8, 15, 16, 17, 31, 64, 65, 79, 128, 155})
    for (const bool strict_before : {true, false}) {
      std::vector<std::int32_t> plain;
      for (int i = 1; i <= n; ++i) {
        const float v = row[i];
        bool maximum = v > 0.25f;
        for (int dx = -1; dx <= 1; ++dx)
          maximum = maximum && (strict_before ? v > above[i + dx] : v >= above[i + dx]) &&
                    v >= below[i + dx];
        maximum = maximum && (strict_before ? v > row[i - 1] : v >= row[i - 1]) && v >= row[i + 1];
        if (maximum) plain.push_back(i - 1);
      }
      if (n > 100) {
        ASSERT_GT(plain.size(), 3u);  // (the data have maxima to find)
      }
      for (const simd::Target& target : simd::available_targets()) {
        simd::force_target(target.bits);
        std::vector<std::int32_t> found(n + kernels::kMaximaSlack);
        const int count = kernels::local_maxima_row(above + 1, row + 1, below + 1, n, 0.25f,
                                                    strict_before, found.data());
        found.resize(count);
        EXPECT_EQ(found, plain) << target.name << ", n " << n
                                << (strict_before ? ", strict before" : "");
      }
    }
  simd::force_target(0);
}

// Lucas-Kanade's window samples: on every target, the plain bilinear formula for the window's
// lanes and 0 for the rest of each row.
TEST(Simd, BilinearWindowEqualsThePlainFormulaOnEveryTarget) {
  const int side = 15, stride = 40;
  const cv::Mat plane = testing_maps::noise(stride, side + 2, 81) * 255.0f;
  const float w[4] = {0.42f, 0.18f, 0.28f, 0.12f};
  cv::Mat plain(side, kernels::kPartialSums, CV_32F, cv::Scalar(0));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const float *a = plane.ptr<float>(j) + 3, *b = plane.ptr<float>(j + 1) + 3;
      plain.at<float>(j, i) = (w[0] * a[i] + w[1] * a[i + 1]) + (w[2] * b[i] + w[3] * b[i + 1]);
    }
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    cv::Mat window(side, kernels::kPartialSums, CV_32F, cv::Scalar(-1));
    kernels::bilinear_window(plane.ptr<float>() + 3, stride, side, w, window.ptr<float>());
    EXPECT_EQ(testing_maps::count_different_bits(window, plain), 0) << target.name;
  }
  simd::force_target(0);
}

// The creation-window means v_k of a whole row at once: bit-identical on every target to
// window_mean of each clipped window, for windows narrower and wider than the map.
TEST(Simd, WindowMeansEqualThePlainWindowMeanOnEveryTarget) {
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    for (const int width : {5, 37, 160}) {
      const cv::Mat m = testing_maps::noise(width, 30, width);
      const MapView v = view(m);
      for (const int half_width : {0, 3, 8, 40}) {
        std::vector<float> column_sums(width), means(width);
        kernels::window_means(v, 22, 28, half_width, column_sums.data(), means.data());
        for (int k = 0; k < width; ++k) {
          const float plain = kernels::window_mean(
              v, {std::max(0, k - half_width), std::min(width - 1, k + half_width), 22, 28});
          EXPECT_EQ(means[k], plain) << "width " << width << " half width " << half_width
                                     << " column " << k << ", " << simd::active_target().name;
        }
        out.push_back(cv::Mat(means, true));
      }
    }
    return out;
  });
}

TEST(Simd, ResampleKernelsAreBitIdenticalAcrossTargets) {
  const cv::Mat f = testing_maps::noise(53, 37, 5);
  const cv::Mat bgr = testing_maps::textured_bgr(101, 67, 6);
  expect_same_on_every_target([&] {
    std::vector<cv::Mat> out;
    cv::Mat down(19, 27, CV_32F);
    std::vector<float> scratch(53);
    kernels::pyr_down(view(f), scratch.data(), span(down));
    out.push_back(down);
    // Shrinking by non-integer factors, growing, and both at once.
    for (cv::Size to : {cv::Size(20, 15), cv::Size(131, 90), cv::Size(40, 80)}) {
      cv::Mat plane(to, CV_32F), image(to, CV_8UC3);
      const auto planes = kernels::make_resampling(53, 37, to.width, to.height, 1);
      const auto images = kernels::make_resampling(101, 67, to.width, to.height, 3);
      scratch.resize(std::max(planes.scratch_size(), images.scratch_size()));
      kernels::resample(view(f), planes, scratch.data(), span(plane));
      kernels::resample(byte_view(bgr), images, scratch.data(), byte_span(image));
      out.push_back(plane);
      out.push_back(image);
    }
    // The x pass without gathers: 1/4 of a plane, 1/3 of an image's width, twice an image's.
    cv::Mat plane(9, 13, CV_32F), image(22, 33, CV_8UC3), doubled(80, 202, CV_8UC3);
    const auto quarter = kernels::make_resampling(52, 36, 13, 9, 1);
    const auto third = kernels::make_resampling(99, 67, 33, 22, 3);
    const auto twice = kernels::make_resampling(101, 67, 202, 80, 3);
    scratch.resize(std::max({quarter.scratch_size(), third.scratch_size(), twice.scratch_size()}));
    kernels::resample(view(f(cv::Rect(0, 0, 52, 36))), quarter, scratch.data(), span(plane));
    kernels::resample(byte_view(bgr(cv::Rect(0, 0, 99, 67))), third, scratch.data(),
                      byte_span(image));
    kernels::resample(byte_view(bgr), twice, scratch.data(), byte_span(doubled));
    out.push_back(plane);
    out.push_back(image);
    out.push_back(doubled);
    return out;
  });
}

TEST(Simd, WholeDetectorIsBitIdenticalAcrossTargets) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 8});
  expect_same_on_every_target([&] {
    Detector detector{Config{}};
    for (int i = 0; i < sequence.size(); ++i) detector.process(sequence.frame(i).bgr);
    const DebugMaps m = detector.debug_maps();
    return std::vector<cv::Mat>{m.conspicuity_intensity.clone(),
                                m.conspicuity_colour.clone(),
                                m.backprojection.clone(),
                                m.pheromone_intensity.clone(),
                                m.pheromone_colour.clone(),
                                m.saliency.clone(),
                                m.field.clone()};
  });
}

TEST(Simd, EnvironmentSwitchSelectsScalarAndRejectsUnknownNames) {
  setenv("TRAILSWARM_SIMD", "scalar", 1);
  simd::apply_simd_environment();
  EXPECT_EQ(simd::active_target().name, simd::scalar_target().name);
  EXPECT_GE(simd::available_targets().size(), 2u) << "forcing must not hide the other targets";
  setenv("TRAILSWARM_SIMD", "NEON9000", 1);
  EXPECT_THROW(simd::apply_simd_environment(), std::invalid_argument);
  unsetenv("TRAILSWARM_SIMD");
  simd::force_target(0);
  EXPECT_EQ(simd::active_target().name, simd::available_targets().front().name);
}

}  // namespace
}  // namespace trailswarm
