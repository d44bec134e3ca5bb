// Stage T, the trail model (pipeline/trail_model.hpp): its kernels bit for bit against plain
// references, and the model's behaviour on synthetic views with and without a trail.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernels/map_kernels.hpp"
#include "kernels/trail_kernels.hpp"
#include "pipeline/appearance.hpp"
#include "pipeline/blob.hpp"
#include "pipeline/trail_model.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

// ---------------------------------------------------------------------------------------------
// Kernels

// A map of small integers in [-range, range] (exact in float: sums and quarter fractions of
// them carry no rounding), or of arbitrary floats.
cv::Mat integer_map(int w, int h, int range, std::uint32_t seed) {
  cv::Mat m(h, w, CV_32F);
  cv::RNG rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<float>(y, x) = static_cast<float>(rng.uniform(-range, range + 1));
  return m;
}

std::vector<float> prefix_sums(const cv::Mat& m) {
  std::vector<float> prefix(static_cast<std::size_t>(m.cols + 1) * m.rows);
  kernels::row_prefix_sums(view(m), prefix.data());
  return prefix;
}

TEST(TrailKernels, RowPrefixSumsEqualAPlainLoopInTheSameOrder) {
  // Odd sizes, a single column, and a view into a wider map (its stride is not its width).
  const cv::Mat wide = testing_maps::noise(71, 9, 3) * 200 - 100;
  for (const cv::Mat& m : {cv::Mat(testing_maps::noise(37, 5, 1) * 1000 - 500),
                           cv::Mat(testing_maps::noise(1, 4, 2)), wide(cv::Rect(13, 2, 29, 6))}) {
    const std::vector<float> prefix = prefix_sums(m);
    for (int y = 0; y < m.rows; ++y) {
      float sum = 0;  // float, left to right: the kernel's order
      ASSERT_EQ(prefix[static_cast<std::size_t>(y) * (m.cols + 1)], 0.0f);
      for (int x = 0; x < m.cols; ++x) {
        sum += m.at<float>(y, x);
        const float entry = prefix[static_cast<std::size_t>(y) * (m.cols + 1) + x + 1];
        ASSERT_EQ(std::memcmp(&entry, &sum, sizeof sum), 0) << m.size() << " at " << x << ", " << y;
      }
    }
  }
}

TEST(TrailKernels, SpanSumIsZeroForAnEmptyOrReversedSpan) {
  const cv::Mat m = integer_map(9, 1, 5, 4);
  const std::vector<float> prefix = prefix_sums(m);
  for (const auto& [l, r] : {std::pair{3.0f, 3.0f}, std::pair{4.5f, 2.25f}, std::pair{9.0f, 0.0f},
                             std::pair{-2.0f, -3.0f}, std::pair{12.0f, 11.0f}}) {
    const float s = kernels::span_sum(prefix.data(), 9, l, r);
    EXPECT_EQ(std::memcmp(&s, "\0\0\0\0", sizeof s), 0) << "[" << l << ", " << r << "): " << s;
  }
}

TEST(TrailKernels, SpanSumOfTheWholeRowIsTheRowSumAndClipsToTheRow) {
  const cv::Mat m = testing_maps::noise(23, 1, 5) * 10 - 3;
  const std::vector<float> prefix = prefix_sums(m);
  float row_sum = 0;
  for (int x = 0; x < 23; ++x) row_sum += m.at<float>(0, x);
  EXPECT_EQ(kernels::span_sum(prefix.data(), 23, 0, 23), row_sum);
  EXPECT_EQ(kernels::span_sum(prefix.data(), 23, -7.5f, 40), row_sum);
  for (const float x : {0.0f, 1.0f, 6.25f, 11.5f, 22.75f, 23.0f}) {
    EXPECT_EQ(kernels::span_sum(prefix.data(), 23, -3.25f, x),
              kernels::span_sum(prefix.data(), 23, 0, x))
        << x;
    EXPECT_EQ(kernels::span_sum(prefix.data(), 23, x, 30.5f),
              kernels::span_sum(prefix.data(), 23, x, 23))
        << x;
  }
}

// Pixel x covers [x, x + 1): the span's sum is the integral of the piecewise constant row,
// linear in a fractional edge. On small integers and quarter-pixel edges every step is exact,
// so the kernel must equal the exact integral.
TEST(TrailKernels, SpanSumIsTheIntegralOfThePiecewiseConstantRow) {
  const int w = 11;
  const cv::Mat m = integer_map(w, 1, 6, 6);
  const std::vector<float> prefix = prefix_sums(m);
  auto integral = [&](double l, double r) {
    double sum = 0;
    for (int x = 0; x < w; ++x)
      sum += m.at<float>(0, x) * std::max(0.0, std::min(r, x + 1.0) - std::max(l, double(x)));
    return sum;
  };
  for (int li = -8; li <= 4 * w + 8; ++li)
    for (int ri = li + 1; ri <= 4 * w + 8; ++ri) {
      const float l = li / 4.0f, r = ri / 4.0f;
      ASSERT_EQ(static_cast<double>(kernels::span_sum(prefix.data(), w, l, r)), integral(l, r))
          << "[" << l << ", " << r << ")";
    }
  // Between quarter pixels too (not exact: within rounding of the prefix entries).
  const cv::Mat f = testing_maps::noise(w, 1, 7) * 4 - 1;
  const std::vector<float> fp = prefix_sums(f);
  for (int x = 0; x < w; ++x)
    for (const float t : {0.1f, 0.3f, 0.7f, 0.9f}) {
      const double expected = fp[x] + static_cast<double>(t) * f.at<float>(0, x);
      EXPECT_NEAR(kernels::span_sum(fp.data(), w, 0, x + t), expected, 1e-5) << x << " + " << t;
    }
}

// refine_edge's problem, solved by trying every offset sequence: the total of a sequence is
// accumulated in the kernel's order (row 0's gain, then per row: minus the step, plus the gain).
struct EdgeProblem {
  std::vector<float> prefix, initial;
  int w = 0, n = 0, radius = 0, max_step = 1;
  float step_cost = 0, offset_cost = 0, sign = 1;

  float gain(int k, int offset) const {
    const float* row = prefix.data() + static_cast<std::size_t>(k) * (w + 1);
    return sign * kernels::span_sum(row, w, 0, initial[k] + static_cast<float>(offset)) -
           offset_cost * static_cast<float>(std::abs(offset));
  }
  float total(const std::vector<int>& offsets) const {
    float t = gain(0, offsets[0]);
    for (int k = 1; k < n; ++k)
      t = t - step_cost * static_cast<float>(std::abs(offsets[k] - offsets[k - 1])) +
          gain(k, offsets[k]);
    return t;
  }
  // The best sequence; ties: the lowest offset of the last row, then of each row before it (the
  // order in which the kernel's backtrack meets them).
  std::vector<int> brute_force() const {
    std::vector<int> offsets(n, -radius), best;
    float best_total = -std::numeric_limits<float>::infinity();
    auto reverse_less = [&](const std::vector<int>& a, const std::vector<int>& b) {
      for (int k = n - 1; k >= 0; --k)
        if (a[k] != b[k]) return a[k] < b[k];
      return false;
    };
    while (true) {
      bool allowed = true;
      for (int k = 1; k < n; ++k) allowed &= std::abs(offsets[k] - offsets[k - 1]) <= max_step;
      if (allowed) {
        const float t = total(offsets);
        if (t > best_total || (t == best_total && reverse_less(offsets, best))) {
          best_total = t;
          best = offsets;
        }
      }
      int k = 0;
      while (k < n && offsets[k] == radius) offsets[k++] = -radius;
      if (k == n) return best;
      ++offsets[k];
    }
  }
  std::vector<int> kernel() const {
    const int states = 2 * radius + 1;
    std::vector<float> value(static_cast<std::size_t>(n) * states), refined(n, NAN);
    std::vector<int> choice(static_cast<std::size_t>(n) * states);
    kernels::refine_edge(prefix.data(), w, n, initial.data(), radius, max_step, step_cost,
                         offset_cost, sign, value.data(), choice.data(), refined.data());
    std::vector<int> offsets(n);
    for (int k = 0; k < n; ++k) {
      const float offset = refined[k] - initial[k];
      EXPECT_EQ(offset, std::round(offset)) << "row " << k << ": not a whole-pixel offset";
      offsets[k] = static_cast<int>(offset);
    }
    return offsets;
  }
};

std::string describe(const EdgeProblem& p) {
  std::ostringstream s;
  s << "n " << p.n << " radius " << p.radius << " max_step " << p.max_step << " sign " << p.sign
    << " costs " << p.step_cost << "/" << p.offset_cost << " initial";
  for (float e : p.initial) s << " " << e;
  return s.str();
}

TEST(TrailKernels, RefineEdgeFindsTheBestOffsetsOfABruteForceSearch) {
  cv::RNG rng(8);
  int cases = 0;
  for (int n = 1; n <= 5; ++n)
    for (int radius = 0; radius <= 2; ++radius)
      for (int max_step : {1, 2})
        for (float sign : {1.0f, -1.0f})
          for (int trial = 0; trial < 12; ++trial) {
            EdgeProblem p;
            p.w = 7;
            p.n = n;
            p.radius = radius;
            p.max_step = max_step;
            p.sign = sign;
            // Costs and edges in quarters, evidence in small integers (trial 0: all zero, every
            // sequence ties but for its costs): exact arithmetic, so ties are real ties.
            p.step_cost = rng.uniform(0, 5) / 4.0f;
            p.offset_cost = rng.uniform(0, 3) / 4.0f;
            p.prefix = prefix_sums(trial == 0 ? cv::Mat::zeros(n, p.w, CV_32F)
                                              : integer_map(p.w, n, 3, rng.next()));
            for (int k = 0; k < n; ++k) p.initial.push_back(rng.uniform(-6, 4 * p.w + 7) / 4.0f);
            const std::vector<int> expected = p.brute_force(), actual = p.kernel();
            ASSERT_EQ(p.total(actual), p.total(expected)) << describe(p);
            ASSERT_EQ(actual, expected) << describe(p);
            ++cases;
          }
  EXPECT_EQ(cases, 5 * 3 * 2 * 2 * 12);
}

TEST(TrailKernels, RefineEdgeWithoutEvidenceKeepsTheInitialEdgesOrTiesToTheLowestOffset) {
  EdgeProblem p;
  p.w = 9;
  p.n = 4;
  p.radius = 2;
  p.prefix = prefix_sums(cv::Mat::zeros(4, 9, CV_32F));
  p.initial = {2.0f, 3.5f, 4.0f, 5.25f};
  p.offset_cost = 0.25f;  // moving costs: stay
  EXPECT_EQ(p.kernel(), std::vector<int>(4, 0));
  p.offset_cost = 0;  // everything ties: the lowest offsets
  EXPECT_EQ(p.kernel(), std::vector<int>(4, -2));
  p.n = 0;  // no row: nothing written
  float untouched = 7;
  kernels::refine_edge(p.prefix.data(), p.w, 0, p.initial.data(), 2, 1, 0, 0, 1, nullptr, nullptr,
                       &untouched);
  EXPECT_EQ(untouched, 7);
}

// The documented level starts (trail_kernels.hpp): floor(4/3 log2(1 + v)), rounded.
constexpr float kLevelStarts[7] = {0.68f, 1.83f, 3.76f, 7.0f, 12.45f, 21.63f, 37.05f};

TEST(TrailKernels, LogLevelChangesExactlyAtEachBound) {
  EXPECT_EQ(kernels::log_level(0), 0);
  EXPECT_EQ(kernels::log_level(-1), 0);
  for (int k = 0; k < 7; ++k) {
    const float bound = kLevelStarts[k];
    EXPECT_EQ(kernels::log_level(bound), k + 1) << bound;
    EXPECT_EQ(kernels::log_level(std::nextafter(bound, 0.0f)), k) << bound;
    EXPECT_EQ(kernels::log_level(std::nextafter(bound, 100.0f)), k + 1) << bound;
    // The bound is the formula's, to within its rounding.
    EXPECT_NEAR(bound, std::exp2(0.75 * (k + 1)) - 1, 0.005 * bound) << k + 1;
  }
  EXPECT_EQ(kernels::log_level(1e6f), 7);
  EXPECT_EQ(kernels::log_level(std::numeric_limits<float>::infinity()), 7);
  // Non-decreasing, one level at a time.
  int previous = 0;
  for (float v = 0; v < 60; v += 0.01f) {
    const int level = kernels::log_level(v);
    ASSERT_TRUE(level == previous || level == previous + 1) << v;
    previous = level;
  }
}

TEST(TrailKernels, GreyAndSquareAreTheChannelMeanAndItsSquare) {
  // Every channel sum 0..765, split over the channels in two ways, then random pixels.
  std::vector<std::uint8_t> bgr;
  for (int sum = 0; sum <= 765; ++sum) {
    const int b = std::min(255, sum), g = std::min(255, sum - b), r = sum - b - g;
    for (const auto& p : {std::array{b, g, r}, std::array{r, b, g}})
      for (int c : p) bgr.push_back(static_cast<std::uint8_t>(c));
  }
  cv::RNG rng(9);
  for (int i = 0; i < 3000; ++i) bgr.push_back(static_cast<std::uint8_t>(rng.uniform(0, 256)));
  const int n = static_cast<int>(bgr.size() / 3);
  std::vector<float> grey(n + 1, -1), square(n + 1, -1);
  kernels::grey_and_square(bgr.data(), n, grey.data(), square.data());
  for (int i = 0; i < n; ++i) {
    const int sum = bgr[3 * i] + bgr[3 * i + 1] + bgr[3 * i + 2];
    const float expected = static_cast<float>(sum / 3.0);  // (correctly rounded: never a tie)
    ASSERT_EQ(grey[i], expected) << "pixel " << i << ", sum " << sum;
    ASSERT_EQ(square[i], expected * expected) << "pixel " << i << ", sum " << sum;
  }
  EXPECT_EQ(grey[n], -1);  // nothing past the n pixels
  EXPECT_EQ(square[n], -1);
}

// ---------------------------------------------------------------------------------------------
// The model

// The trail model fed as the detector feeds it (the cues computed from the frame, the map-size
// image by cv::resize; learning while a trail is present), without the swarm and the field
// unless given: S and F~ are zero by default, so the evidence is the appearance cues alone.
const cv::Size kFrame{640, 480}, kMap{160, 120};
constexpr int kScale = 4;  // frame pixels per map pixel

class ModelRun {
 public:
  explicit ModelRun(const Config& config = Config{})
      : ego_(config, kFrame, kMap),
        cues_(kFrame, kMap),
        model_(config, kMap.width, kMap.height),
        zero_(kMap, CV_32F, cv::Scalar(0)) {}

  const TrailEstimate& update(const cv::Mat& frame,
                              const cv::Matx33d& homography = cv::Matx33d::eye(),
                              const cv::Mat& saliency = cv::Mat(), bool featureless = false) {
    cv::resize(frame, map_bgr_, kMap, 0, 0, cv::INTER_AREA);
    AppearanceModel::bin_indices(map_bgr_, map_bins_);
    cues_.compute(frame, map_bgr_, map_bins_, cue_map_);
    const TrailEstimate& e = model_.update(
        {cue_map_, saliency.empty() ? zero_ : saliency, zero_, ego_, homography, featureless});
    if (e.present) model_.learn(cue_map_, ego_);
    return e;
  }
  const TrailModel& model() const { return model_; }

 private:
  EgoMask ego_;
  TrailCues cues_;
  TrailModel model_;
  cv::Mat zero_, map_bgr_, map_bins_, cue_map_;
};

// Map coordinates of a translation by dx map pixels.
cv::Matx33d translation(double dx) {
  return {1, 0, dx, 0, 1, 0, 0, 0, 1};
}

// A trail leaning left as it recedes (its far end left of its near end).
constexpr testing_maps::Trapezoid kLeaningTrail{340, 150, 170, 230, 24};

// What the model reports of a frame, for the failure messages.
std::string describe(const TrailEstimate& e) {
  std::ostringstream s;
  const TrailShape& t = e.shape;
  s << "presence " << e.presence << ", shape " << t.bottom_x << " " << t.bottom_half_width << " "
    << t.apex_x << " " << t.apex_y << " " << t.apex_half_width << " " << t.bend << ", cues";
  for (float c : e.cues) s << " " << c;
  return s.str();
}

// The estimate's region and edges against the true trapezoid: the region's IoU with it (at least
// min_iou), the heading within a degree of the truth's, the bottom row's edges within 1.5 map
// pixels of the truth's and the top row within 2 rows of the trapezoid's top.
void expect_fits(const TrailModel& model, const testing_maps::Trapezoid& trail, double min_iou,
                 const std::string& at) {
  const TrailEstimate& e = model.estimate();
  const cv::Mat truth = trail.map_mask(kMap, kScale);
  EXPECT_GT(testing_maps::iou(model.region(), truth), min_iou) << at << ": " << describe(e);
  const std::optional<double> heading = trail_heading_deg(model.region(), kScale, kScale);
  ASSERT_TRUE(heading) << at;
  EXPECT_NEAR(*heading, *trail_heading_deg(truth, kScale, kScale), 1.0) << at;
  ASSERT_FALSE(e.left.empty()) << at;
  EXPECT_NEAR(e.left.back(), (trail.bottom_x - trail.bottom_half) / kScale, 1.5) << at;
  EXPECT_NEAR(e.right.back(), (trail.bottom_x + trail.bottom_half) / kScale, 1.5) << at;
  EXPECT_NEAR(e.top_row, trail.top_y / kScale, 2.0) << at;
}

// A trail clear in colour and texture is found from a cold start (before anything is learned)
// and after: its region, its lean (about -20 degrees) and its edges, present with confidence.
TEST(TrailModel, FitsAClearTrailBeforeAndAfterLearning) {
  ModelRun run;
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  ASSERT_LT(*trail_heading_deg(kLeaningTrail.map_mask(kMap, kScale), kScale, kScale), -15);
  for (int i = 0; i < 5; ++i) {
    const TrailEstimate& e = run.update(frame);
    const std::string at = "frame " + std::to_string(i);
    EXPECT_TRUE(e.present) << at << ": " << describe(e);
    EXPECT_GT(e.presence, 0.9f) << at;
    expect_fits(run.model(), kLeaningTrail, 0.95, at);
  }
  EXPECT_TRUE(run.model().learned());
}

// A two-track trail: two tan tracks with the grass between them, a median that narrows to a
// point at the trail's far end. The median is found once the tracks' appearance is learned and
// is left out of the region, which then fits the tracks, not the whole trapezoid; with
// trail.median off the region is the whole trapezoid. A single-track trail has no median.
TEST(TrailModel, LeavesATwoTrackTrailsGrassMedianOutOfTheRegion) {
  constexpr testing_maps::Trapezoid kTrail{320, 200, 180, 320, 30};
  constexpr testing_maps::Trapezoid kMedian{320, 70, 180, 320, 0};
  const cv::Mat frame = testing_maps::two_track_scene(kFrame, 3, kTrail, kMedian);
  const cv::Mat trapezoid = kTrail.map_mask(kMap, kScale);
  const cv::Mat truth = trapezoid & ~kMedian.map_mask(kMap, kScale);
  for (const bool median : {true, false}) {
    Config config;
    config.trail.median = median;
    ModelRun run(config);
    for (int i = 0; i < 8; ++i) run.update(frame);
    const TrailEstimate& e = run.model().estimate();
    const std::string at = median ? "median on: " : "median off: ";
    ASSERT_TRUE(e.present) << at << describe(e);
    if (median) {
      ASSERT_EQ(e.median_left.size(), e.left.size()) << at;
      ASSERT_EQ(e.median_right.size(), e.left.size()) << at;
      EXPECT_GT(testing_maps::iou(run.model().region(), truth), 0.85) << at << describe(e);
      // On the bottom row the median's edges are within 1.5 map pixels of the truth's.
      EXPECT_NEAR(e.median_left.back(), (kMedian.bottom_x - kMedian.bottom_half) / kScale, 1.5);
      EXPECT_NEAR(e.median_right.back(), (kMedian.bottom_x + kMedian.bottom_half) / kScale, 1.5);
    } else {
      EXPECT_TRUE(e.median_left.empty()) << at;
      EXPECT_GT(testing_maps::iou(run.model().region(), trapezoid), 0.9) << at << describe(e);
    }
  }
  ModelRun single;
  const cv::Mat one_track = testing_maps::grass_scene(kFrame, 3, &kLeaningTrail);
  for (int i = 0; i < 8; ++i) single.update(one_track);
  EXPECT_TRUE(single.model().estimate().median_left.empty()) << describe(single.model().estimate());
}

// A trail whose colours and brightnesses, each on its own, are those of its background: 16 px
// blocks of dark brown and bright green on the trail, of bright brown and dark green beside it
// (each brown and each green one hue and saturation, so one colour bin). Only the pair of colour
// and brightness tells them apart. Block interiors have no texture at all, on the trail or off
// it, so there the evidence is the colour-brightness ratio alone.
TEST(TrailModel, EvidenceTellsColoursByTheirBrightness) {
  constexpr testing_maps::Trapezoid kTrail{320, 170, 200, 320, 40};
  const cv::Vec3b dark_brown(40, 60, 80), bright_brown(100, 150, 200), dark_green(36, 88, 48),
      bright_green(90, 220, 120);
  cv::Mat frame(kFrame, CV_8UC3);
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const bool brown = ((x / 16 + y / 16) & 1) != 0;
      frame.at<cv::Vec3b>(y, x) = kTrail.contains(x + 0.5, y + 0.5, frame.rows)
                                      ? (brown ? dark_brown : bright_green)
                                      : (brown ? bright_brown : dark_green);
    }
  const cv::Mat truth = kTrail.map_mask(kMap, kScale);
  Config config;
  config.trail.cue_weight = 1;  // E's contrast below is then that of the log ratios
  ModelRun run(config);
  for (int i = 0; i < 6; ++i) {
    const TrailEstimate& e = run.update(frame);
    // The mean evidence of the block interiors (map pixels 1 and 2 of each 4) whose 3x3
    // neighbourhood lies wholly on the trail, or wholly beside it.
    double sum[2] = {0, 0};
    int n[2] = {0, 0};
    for (int y = 1; y + 1 < kMap.height; ++y)
      for (int x = 1; x + 1 < kMap.width; ++x) {
        if (x % 4 == 0 || x % 4 == 3 || y % 4 == 0 || y % 4 == 3) continue;
        const int inside = cv::countNonZero(truth(cv::Rect(x - 1, y - 1, 3, 3)));
        if (inside != 0 && inside != 9) continue;
        sum[inside / 9] += run.model().evidence().at<float>(y, x);
        ++n[inside / 9];
      }
    ASSERT_GT(n[0], 100);
    ASSERT_GT(n[1], 100);
    EXPECT_GT(sum[1] / n[1] - sum[0] / n[0], 5.0)
        << "frame " << i << ": on the trail " << sum[1] / n[1] << ", beside it " << sum[0] / n[0]
        << ", " << describe(e);
  }
}

// Without a trail (grass everywhere, no pheromone) nothing is present and nothing is learned.
TEST(TrailModel, UniformGrassShowsNoTrailAndTeachesNothing) {
  ModelRun run;
  const cv::Mat grass = testing_maps::grass_scene(kFrame, 2);
  for (int i = 0; i < 5; ++i) {
    const TrailEstimate& e = run.update(grass);
    EXPECT_FALSE(e.present) << "frame " << i << ": " << describe(e);
    EXPECT_LT(e.presence, 0.01f) << "frame " << i;
    EXPECT_FALSE(run.model().learned()) << "frame " << i;
  }
}

// The vegetation cues: a tan trail through green grass has an interior without green and flanks
// of grass; a strip of smooth green (a mown lane) is green inside and out, and a grey view has no
// green at all.
TEST(TrailModel, VegetationCuesAreTheGreenSharesOfTheInteriorAndItsFlanks) {
  auto cue = [](const TrailEstimate& e, std::string_view name) {
    const auto at = std::find(kPresenceCues.begin(), kPresenceCues.end(), name);
    EXPECT_NE(at, kPresenceCues.end()) << name;
    return e.cues[static_cast<std::size_t>(at - kPresenceCues.begin())];
  };
  const cv::Mat trail = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  {
    ModelRun run;
    const TrailEstimate& e = run.update(trail);
    EXPECT_LT(cue(e, "vegetation"), 0.1f) << describe(e);
    EXPECT_GT(cue(e, "greener_flanks"), 0.6f) << describe(e);
  }
  {
    cv::Mat lane = trail.clone();
    lane.setTo(cv::Scalar(60, 150, 90), kLeaningTrail.map_mask(kFrame, 1.0));
    ModelRun run;
    const TrailEstimate& e = run.update(lane);
    EXPECT_GT(cue(e, "vegetation"), 0.9f) << describe(e);
    EXPECT_NEAR(cue(e, "greener_flanks"), 0.0f, 0.1f) << describe(e);
  }
  {
    cv::Mat grey;
    cv::cvtColor(trail, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(grey, grey, cv::COLOR_GRAY2BGR);
    ModelRun run;
    const TrailEstimate& e = run.update(grey);
    EXPECT_EQ(cue(e, "vegetation"), 0.0f) << describe(e);
    EXPECT_EQ(cue(e, "greener_flanks"), 0.0f) << describe(e);
  }
}

// The answer (that the blob lies on the trail) is the logistic model of its cues with the
// trail.answer_* weights: high on a clear trail, and 0.5 with every weight 0.
TEST(TrailModel, TheAnswerIsTheLogisticModelOfTheShapesCues) {
  const cv::Mat trail = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  const TrailConfig p = Config{}.trail;
  ModelRun run;
  for (int i = 0; i < 3; ++i) {
    const TrailEstimate& e = run.update(trail);
    const auto& c = e.cues;
    const double z = p.answer_bias + p.answer_contrast * c[0] + p.answer_pheromone * c[2] +
                     p.answer_bottom * c[4] + p.answer_similarity * c[8] +
                     p.answer_vegetation * c[9];
    EXPECT_NEAR(e.answer, 1 / (1 + std::exp(-z)), 1e-5) << describe(e);
    EXPECT_GT(e.answer, 0.9f) << describe(e);
  }
  Config flat;
  flat.trail.answer_bias = flat.trail.answer_contrast = flat.trail.answer_pheromone = 0;
  flat.trail.answer_bottom = flat.trail.answer_similarity = flat.trail.answer_vegetation = 0;
  ModelRun flat_run(flat);
  EXPECT_EQ(flat_run.update(trail).answer, 0.5f);
}

// The first appearance is learned on the confirm_frames-th frame in a row with a trail, no
// sooner.
TEST(TrailModel, LearnsOnlyOnceATrailIsConfirmed) {
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  for (int confirm : {1, 3, 5}) {
    Config config;
    config.trail.confirm_frames = confirm;
    ModelRun run(config);
    for (int i = 1; i <= confirm; ++i) {
      ASSERT_TRUE(run.update(frame).present) << "confirm_frames " << confirm << ", frame " << i;
      EXPECT_EQ(run.model().learned(), i == confirm)
          << "confirm_frames " << confirm << ", frame " << i;
    }
  }
}

// With trail.confirm_presence, only frames at that presence count towards confirm_frames: a
// clear trail (presence above 0.9) is learned on the third frame at 0.9, and never at 1, which
// no presence reaches, though it is present on every frame.
TEST(TrailModel, LearnsOnlyFromFramesAtTheConfirmPresence) {
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  for (const float confirm_presence : {0.9f, 1.0f}) {
    Config config;
    config.trail.confirm_presence = confirm_presence;
    ModelRun run(config);
    for (int i = 1; i <= 5; ++i) {
      const std::string at =
          "confirm_presence " + std::to_string(confirm_presence) + ", frame " + std::to_string(i);
      const TrailEstimate& e = run.update(frame);
      ASSERT_TRUE(e.present) << at;
      ASSERT_GT(e.presence, 0.9f) << at;
      EXPECT_EQ(run.model().learned(), confirm_presence < 1 && i >= config.trail.confirm_frames)
          << at;
    }
  }
}

// The learned appearance is forgotten after forget_after frames in a row without a trail, not
// one sooner, and a trail seen in between starts the count again; it is then learned afresh,
// once confirmed again.
TEST(TrailModel, ForgetsTheAppearanceAfterForgetAfterAbsentFramesInARow) {
  Config config;
  config.trail.forget_after = 4;
  ModelRun run(config);
  const cv::Mat trail = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  const cv::Mat flat(kFrame, CV_8UC3, cv::Scalar(60, 120, 80));
  auto absent = [&](int frames, const std::string& at) {
    for (int i = 1; i <= frames; ++i) {
      const TrailEstimate& e = run.update(flat, cv::Matx33d::eye(), cv::Mat(), true);
      EXPECT_FALSE(e.present) << at << ", absent frame " << i;
      EXPECT_LT(e.presence, 0.001f) << at << ", absent frame " << i;
      EXPECT_EQ(run.model().learned(), i < config.trail.forget_after)
          << at << ", absent frame " << i;
    }
  };
  for (int i = 0; i < config.trail.confirm_frames; ++i) run.update(trail);
  ASSERT_TRUE(run.model().learned());
  absent(config.trail.forget_after - 1, "first absence");
  ASSERT_TRUE(run.update(trail).present);  // the count starts again
  absent(config.trail.forget_after, "second absence");
  for (int i = 1; i <= config.trail.confirm_frames; ++i) {
    ASSERT_TRUE(run.update(trail).present) << "back, frame " << i;
    EXPECT_EQ(run.model().learned(), i == config.trail.confirm_frames) << "back, frame " << i;
  }
}

// trail.research_presence. A learned appearance that judges the trail absent (here every
// learned frame is: trail.presence_learned is -100) is checked against the frame's own
// appearance, judged as a cold start judges it. Off (0), the frame shows no trail and the
// appearance is kept; at 0.8 the frame's own appearance shows the trail, and the learned one is
// forgotten, to be learned afresh once confirmed. On uniform grass the frame's own appearance
// shows no trail either, and the learned appearance is kept.
TEST(TrailModel, ResearchReplacesALearnedAppearanceThatMissesTheTrail) {
  const cv::Mat trail = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  const cv::Mat grass = testing_maps::grass_scene(kFrame, 2);
  for (const float research : {0.0f, 0.8f}) {
    Config config;
    config.trail.presence_learned = -100;
    config.trail.research_presence = research;
    ModelRun run(config);
    const std::string at = "research_presence " + std::to_string(research);
    for (int i = 0; i < config.trail.confirm_frames; ++i) ASSERT_TRUE(run.update(trail).present);
    ASSERT_TRUE(run.model().learned()) << at;
    const TrailEstimate& e = run.update(trail);
    EXPECT_EQ(e.present, research > 0) << at << ": " << describe(e);
    EXPECT_EQ(run.model().learned(), research == 0) << at;
    if (research == 0) continue;
    for (int i = 1; i < config.trail.confirm_frames; ++i)
      ASSERT_TRUE(run.update(trail).present) << at << ", frame " << i + 1;
    ASSERT_TRUE(run.model().learned()) << at;
    for (int i = 0; i < 3; ++i) {
      const TrailEstimate& g = run.update(grass);
      EXPECT_FALSE(g.present) << at << ", grass frame " << i << ": " << describe(g);
      EXPECT_TRUE(run.model().learned()) << at << ", grass frame " << i;
    }
  }
}

// A still view of a still trail (the identity homography, nothing learned, so each frame's
// evidence is the same): the tracked shape, moved by the identity, stays where it is.
TEST(TrailModel, AStillTrailKeepsItsShape) {
  Config config;
  config.trail.confirm_frames = 1000;
  ModelRun run(config);
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  run.update(frame);
  const TrailShape first = run.update(frame).shape;
  for (int i = 2; i < 8; ++i) {
    const TrailShape& s = run.update(frame).shape;
    const float moved = std::max(
        {std::fabs(s.bottom_x - first.bottom_x),
         std::fabs(s.bottom_half_width - first.bottom_half_width),
         std::fabs(s.apex_x - first.apex_x), std::fabs(s.apex_y - first.apex_y),
         std::fabs(s.apex_half_width - first.apex_half_width), std::fabs(s.bend - first.bend)});
    EXPECT_LT(moved, 0.01f) << "frame " << i << ": " << describe(run.model().estimate());
  }
}

// The view moves 4 map pixels right per frame and the homography says so: the estimate follows
// the trail, and the previous shape moved by the homography overlaps this one (the overlap cue);
// told the identity instead, the overlap is that of shapes 4 pixels apart.
TEST(TrailModel, FollowsATrailMovedByTheHomography) {
  for (bool told : {true, false}) {
    ModelRun run;
    for (int i = 0; i < 5; ++i) {
      const int shift = 16 * i;  // frame pixels
      const cv::Mat frame = testing_maps::grass_scene(kFrame, 1 + i, &kLeaningTrail, shift);
      const TrailEstimate& e = run.update(frame, translation(told && i > 0 ? 4.0 : 0.0));
      const std::string at = (told ? "moved, frame " : "identity, frame ") + std::to_string(i);
      ASSERT_TRUE(e.present) << at << ": " << describe(e);
      expect_fits(run.model(), kLeaningTrail.shifted(shift), 0.95, at);
      if (i == 0) continue;
      if (told)
        EXPECT_GT(e.cues[3], 0.95f) << at << ": " << describe(e);
      else
        EXPECT_LT(e.cues[3], 0.9f) << at << ": " << describe(e);
    }
  }
}

// trail.tracking false: the previous frames' shapes do not seed the search, so a frame gives the
// shape a fresh model gives it (before anything is learned, when the evidence is the frame's
// own); with tracking they do, and the shape differs.
TEST(TrailModel, WithoutTrackingThePreviousShapesAreIgnored) {
  const cv::Mat before = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail, 48);
  const cv::Mat now = testing_maps::grass_scene(kFrame, 2, &kLeaningTrail);
  for (bool tracking : {false, true}) {
    Config config;
    config.trail.tracking = tracking;
    ModelRun tracked(config), fresh(config);
    tracked.update(before);
    const TrailEstimate& a = tracked.update(now, translation(-12));
    const TrailEstimate& b = fresh.update(now);
    ASSERT_FALSE(tracked.model().learned());
    const bool same = std::memcmp(&a.shape, &b.shape, sizeof a.shape) == 0 && a.left == b.left &&
                      a.right == b.right;
    EXPECT_EQ(same, !tracking) << "tracking " << tracking << "\n  after others: " << describe(a)
                               << "\n  fresh:        " << describe(b);
  }
}

// trail.cold_start: the first appearance from the layout prior ignores S (here S is no evidence,
// pheromone_weight 0, so the shape does not depend on S at all); from the pheromone, it follows
// S: onto the trail when the p-ants marked the trail, off it when they marked a patch of grass.
TEST(TrailModel, ColdStartFromTheLayoutOrFromThePheromone) {
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  cv::Mat on_trail, on_grass(kMap, CV_32F, cv::Scalar(0));
  kLeaningTrail.map_mask(kMap, kScale).convertTo(on_trail, CV_32F, 1 / 255.0);
  on_grass(cv::Rect(125, 60, 30, 60)).setTo(1);
  const cv::Mat truth = kLeaningTrail.map_mask(kMap, kScale);
  for (TrailColdStart start : {TrailColdStart::kLayout, TrailColdStart::kPheromone}) {
    Config config;
    config.trail.cold_start = start;
    config.trail.pheromone_weight = 0;
    ModelRun a(config), b(config);
    const TrailEstimate& trail_marked = a.update(frame, cv::Matx33d::eye(), on_trail);
    const TrailEstimate& grass_marked = b.update(frame, cv::Matx33d::eye(), on_grass);
    const double iou_trail = testing_maps::iou(a.model().region(), truth);
    const double iou_grass = testing_maps::iou(b.model().region(), truth);
    if (start == TrailColdStart::kLayout) {
      EXPECT_EQ(std::memcmp(&trail_marked.shape, &grass_marked.shape, sizeof(TrailShape)), 0)
          << describe(trail_marked) << "\n"
          << describe(grass_marked);
      EXPECT_EQ(trail_marked.left, grass_marked.left);
      EXPECT_EQ(trail_marked.right, grass_marked.right);
      EXPECT_GT(iou_trail, 0.95);
    } else {
      EXPECT_GT(iou_trail, 0.95) << describe(trail_marked);
      EXPECT_LT(iou_grass, 0.1) << describe(grass_marked);
    }
  }
}

// A camera turned away from the trail: the trail enters at the left of the frame, clear of the
// layout prior's bottom-centre sample. Sampled towards the sides too (trail.cold_start_sides),
// the cold start finds it; from the centre alone (the default) it does not.
TEST(TrailModel, ColdStartWithTheSidesFindsATrailAtTheSideOfTheFrame) {
  constexpr testing_maps::Trapezoid kSideTrail{90, 70, 200, 200, 16};
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 3, &kSideTrail);
  const cv::Mat truth = kSideTrail.map_mask(kMap, kScale);
  for (const bool sides : {true, false}) {
    Config config;
    config.trail.cold_start_sides = sides;
    ModelRun run(config);
    for (int i = 0; i < 5; ++i) {
      const TrailEstimate& e = run.update(frame);
      const double iou = testing_maps::iou(run.model().region(), truth);
      const std::string at = std::string(sides ? "with" : "without") + " the sides, frame " +
                             std::to_string(i) + ": IoU " + std::to_string(iou) + ", " +
                             describe(e);
      if (sides) {
        EXPECT_TRUE(e.present) << at;
        EXPECT_GT(iou, 0.8) << at;
      } else {
        EXPECT_FALSE(e.present && iou > 0.5) << at;
      }
    }
  }
}

// The sides (and the narrow sample) are sampled only while the centre's fit judges no trail: on
// a trail in front of the camera the cold start with them gives the centre's estimate bit for
// bit, even with a side kept at any margin (side_margin 0).
TEST(TrailModel, ColdStartSamplesTheSidesOnlyWhenTheCentreFindsNoTrail) {
  const cv::Mat frame = testing_maps::grass_scene(kFrame, 1, &kLeaningTrail);
  Config centre_only, with_sides;
  with_sides.trail.cold_start_sides = true;
  with_sides.trail.side_margin = 0;
  with_sides.trail.cold_start_narrow = 0.1f;  // nor the narrow sample
  ModelRun a(centre_only), b(with_sides);
  for (int i = 0; i < 3; ++i) {
    const TrailEstimate& ea = a.update(frame);
    const TrailEstimate& eb = b.update(frame);
    ASSERT_TRUE(ea.present) << "frame " << i;
    auto values = [](const TrailEstimate& e) {
      const TrailShape& t = e.shape;
      std::vector<float> v = {
          t.bottom_x, t.bottom_half_width, t.apex_x, t.apex_y, t.apex_half_width,
          t.bend,     e.presence,          e.answer};
      v.insert(v.end(), e.cues.begin(), e.cues.end());
      v.insert(v.end(), e.left.begin(), e.left.end());
      v.insert(v.end(), e.right.begin(), e.right.end());
      return v;
    };
    EXPECT_EQ(values(ea), values(eb)) << "frame " << i << ": " << describe(eb);
    EXPECT_EQ(testing_maps::count_different_bits(a.model().region(), b.model().region()), 0)
        << "frame " << i;
  }
}

}  // namespace
}  // namespace trailswarm
