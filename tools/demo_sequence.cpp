#include "tools/demo_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace trailswarm::demo {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Taps and weights of a cubic convolution (a = -0.75, as OpenCV's INTER_CUBIC) that samples
// n source values at each of m destination positions, pixel centres aligned, borders clamped.
struct CubicTaps {
  std::vector<int> index;     // 4 per destination position
  std::vector<float> weight;  // 4 per destination position
};
CubicTaps cubic_taps(int n, int m) {
  CubicTaps taps;
  const double scale = static_cast<double>(n) / m;
  for (int i = 0; i < m; ++i) {
    const double source = (i + 0.5) * scale - 0.5;
    const int first = static_cast<int>(std::floor(source)) - 1;
    const double t = source - std::floor(source);
    constexpr double a = -0.75;
    const double w[4] = {((a * (t + 1) - 5 * a) * (t + 1) + 8 * a) * (t + 1) - 4 * a,
                         ((a + 2) * t - (a + 3)) * t * t + 1,
                         ((a + 2) * (1 - t) - (a + 3)) * (1 - t) * (1 - t) + 1, 0};
    for (int k = 0; k < 4; ++k) {
      taps.index.push_back(std::clamp(first + k, 0, n - 1));
      taps.weight.push_back(static_cast<float>(k < 3 ? w[k] : 1 - w[0] - w[1] - w[2]));
    }
  }
  return taps;
}

// Bicubic upsampling written out here rather than cv::resize: Debian's arm64 OpenCV rounds
// differently (it fuses multiply-adds), and the demo must be the same frames on every machine,
// so that its outputs can be compared across architectures (docs/platforms.md).
cv::Mat upsample_cubic(const cv::Mat& grid, cv::Size size) {
  const CubicTaps across = cubic_taps(grid.cols, size.width),
                  down = cubic_taps(grid.rows, size.height);
  cv::Mat rows(grid.rows, size.width, CV_32F), out(size, CV_32F);
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < size.width; ++x) {
      float v = 0;
      for (int k = 0; k < 4; ++k)
        v += across.weight[4 * x + k] * grid.at<float>(y, across.index[4 * x + k]);
      rows.at<float>(y, x) = v;
    }
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      float v = 0;
      for (int k = 0; k < 4; ++k)
        v += down.weight[4 * y + k] * rows.at<float>(down.index[4 * y + k], x);
      out.at<float>(y, x) = v;
    }
  return out;
}

// Multi-scale value noise in about [-1, 1]: random coarse grids upsampled with bicubic
// interpolation, each octave twice as fine and half as strong. cells = grid size of octave 0.
cv::Mat fractal_noise(cv::Size size, cv::Size2f cells, int octaves, cv::RNG& rng) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  float amplitude = 1.0f, total = 0.0f;
  for (int o = 0; o < octaves; ++o, amplitude *= 0.5f, cells *= 2.0f) {
    cv::Mat grid(std::max(2, cvRound(cells.height)), std::max(2, cvRound(cells.width)), CV_32F);
    for (int y = 0; y < grid.rows; ++y)
      for (int x = 0; x < grid.cols; ++x) grid.at<float>(y, x) = rng.uniform(-1.0f, 1.0f);
    const cv::Mat layer = upsample_cubic(grid, size);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) sum.at<float>(y, x) += amplitude * layer.at<float>(y, x);
    total += amplitude;
  }
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) sum.at<float>(y, x) /= total;
  return sum;
}

cv::Vec3f mix(const cv::Vec3f& a, const cv::Vec3f& b, float t) {
  return a * (1.0f - t) + b * t;
}
float clamp01(float v) {
  return std::clamp(v, 0.0f, 1.0f);
}
float smoothstep(float v) {
  v = clamp01(v);
  return v * v * (3.0f - 2.0f * v);
}

cv::Matx33d rotation(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  const cv::Matx33d ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  const cv::Matx33d rx(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const cv::Matx33d rz(cr, -sr, 0, sr, cr, 0, 0, 0, 1);
  return rz * rx * ry;
}

}  // namespace

DemoSequence::DemoSequence(const DemoOptions& options) : options_(options) {
  if (options.frames <= 0 || options.size.width < 16 || options.size.height < 16)
    throw std::invalid_argument("DemoSequence: need frames > 0 and a frame size of at least 16x16");
  const int w = options.size.width, h = options.size.height;
  // Sway amplitudes: yaw shifts the view by up to 15% of the width, pitch by 3% of the height.
  const double f = w;  // focal length in pixels
  const double max_yaw = std::atan(0.15 * w / f), max_pitch = std::atan(0.03 * h / f);
  const double max_roll = 3.0 * std::numbers::pi / 180.0;
  const cv::Matx33d k_out(f, 0, 0.5 * w, 0, f, 0.5 * h, 0, 0, 1);
  // Canvas (at least 1.4x the output) large enough that the views at the extreme angles stay
  // inside it: back-project the output corners through the inverse rotation, around the centre.
  double ex = 0.7 * w, ey = 0.7 * h;
  for (int signs = 0; signs < 8; ++signs) {
    const cv::Matx33d r =
        rotation(signs & 1 ? max_yaw : -max_yaw, signs & 2 ? max_pitch : -max_pitch,
                 signs & 4 ? max_roll : -max_roll);
    for (const cv::Point2d corner :
         {cv::Point2d(0, 0), {w - 1.0, 0}, {0, h - 1.0}, {w - 1.0, h - 1.0}}) {
      const cv::Vec3d d = r.t() * (k_out.inv() * cv::Vec3d(corner.x, corner.y, 1));
      ex = std::max(ex, std::abs(f * d[0] / d[2]) + 2.0);  // +2: bilinear neighbour and rounding
      ey = std::max(ey, std::abs(f * d[1] / d[2]) + 2.0);
    }
  }
  const int cw = 2 * static_cast<int>(std::ceil(ex)), ch = 2 * static_cast<int>(std::ceil(ey));
  cv::RNG rng(0x7452A11ull ^ (static_cast<std::uint64_t>(options.seed) << 20));

  // Scene geometry in canvas pixels, as seen by the unrotated camera (output centred on canvas).
  const float top = 0.5f * (ch - h), bottom = top + h;
  const float horizon = top + 0.27f * h;
  const float vanish = horizon + 0.01f * h;  // trail vanishing row, just below the horizon
  const float bottom_half = 0.2f * w;        // trail half-width at the output's bottom row
  const float bend = (rng.uniform(0, 2) ? 1.0f : -1.0f) * 0.22f * w;  // lateral offset at vanish
  const float band_y = top + 0.52f * h, band_half = 0.018f * h;       // interruption band
  const float soil_a = 0.05f * w, soil_b = 0.028f * w, soil_y = top + 0.72f * h;

  // Trail centreline and half-width per row: perspective narrowing and a quadratic bend.
  auto depth = [&](float y) { return (bottom - y) / (bottom - vanish); };  // 0 bottom, 1 vanish
  auto centre = [&](float y) {
    const float u = depth(y);
    return 0.5f * cw + bend * u * u;
  };
  auto half_width = [&](float y) { return bottom_half * std::max(0.0f, 1.0f - depth(y)); };
  // Soil patch on the side opposite the bend, a clear gap away from the trail edge.
  const float soil_x =
      centre(soil_y) - std::copysign(half_width(soil_y) + 0.09f * w + soil_a, bend);

  // Noise fields: broad colour patches, medium clumps, grass-blade streaks, per-pixel grain.
  const cv::Size cs(cw, ch);
  const cv::Mat patches = fractal_noise(cs, {3, 3}, 3, rng);
  const cv::Mat clumps = fractal_noise(cs, {16, 12}, 3, rng);
  const cv::Mat blades = fractal_noise(cs, {cw / 3.0f, ch / 24.0f}, 1, rng);
  const cv::Mat trail_tex = fractal_noise(cs, {24, 18}, 4, rng);
  cv::Mat grain(cs, CV_32F);
  // About normal (the sum of four uniforms), standard deviation 0.05; drawn here, as OpenCV's
  // float fills round differently on arm64.
  for (int y = 0; y < grain.rows; ++y)
    for (int x = 0; x < grain.cols; ++x) {
      float sum = 0;
      for (int k = 0; k < 4; ++k) sum += rng.uniform(-1.0f, 1.0f);
      grain.at<float>(y, x) = sum * (0.05f * std::numbers::sqrt3_v<float> / 2);
    }
  // 1-D noise for the irregular trail edges, the interruption band outline and the treeline.
  // Each edge = smooth wobble (relative to the width) + pixel-scale fray.
  const cv::Mat wobble_l = fractal_noise({ch, 1}, {10, 1}, 2, rng),
                fray_l = fractal_noise({ch, 1}, {120, 1}, 1, rng);
  const cv::Mat wobble_r = fractal_noise({ch, 1}, {10, 1}, 2, rng),
                fray_r = fractal_noise({ch, 1}, {120, 1}, 1, rng);
  const cv::Mat band_wave = fractal_noise({cw, 1}, {8, 1}, 2, rng);
  const cv::Mat trees = fractal_noise({cw, 1}, {40, 1}, 3, rng);

  // Pebbles: small darker/lighter specks, smaller with distance; only used on trail and soil.
  cv::Mat specks(cs, CV_32F, cv::Scalar(1.0f));
  for (int i = 0, n = cw * ch / 150; i < n; ++i) {
    const float y = rng.uniform(vanish, static_cast<float>(ch));
    const int r = std::max(1, cvRound(2.5f * (y - vanish) / (ch - vanish)));
    // One draw per statement: C++ leaves the order of arguments unspecified (GCC takes them
    // right to left on x86-64, left to right on arm64). This is the order x86-64 drew them in.
    const float value = rng.uniform(0.6f, 1.3f);
    const int x = rng.uniform(0, cw);
    cv::circle(specks, {x, cvRound(y)}, r, value, cv::FILLED);
  }

  const cv::Vec3f sky_top(205, 178, 155), sky_low(214, 208, 202);  // BGR
  const cv::Vec3f green(45, 112, 52), olive(38, 100, 92), brown(32, 56, 72), tree(34, 62, 38);
  const cv::Vec3f sand(132, 172, 200), soil(118, 156, 190);
  canvas_.create(cs, CV_8UC3);
  canvas_trail_ = cv::Mat::zeros(cs, CV_8UC1);
  for (int y = 0; y < ch; ++y) {
    const float fy = static_cast<float>(y);
    const float c = centre(fy), hw = half_width(fy);
    // Edge jitter grows with the local width, plus a pixel or two everywhere.
    const float xl =
        c - hw * (1.0f + 0.15f * wobble_l.at<float>(0, y)) - 2.0f * fray_l.at<float>(0, y);
    const float xr =
        c + hw * (1.0f + 0.15f * wobble_r.at<float>(0, y)) + 2.0f * fray_r.at<float>(0, y);
    const float haze = 0.4f * std::pow(1.0f - clamp01((fy - horizon) / (ch - horizon)), 4.0f);
    for (int x = 0; x < cw; ++x) {
      const float g = grain.at<float>(y, x);
      cv::Vec3f col;
      const float tree_top = horizon - h * (0.035f + 0.025f * trees.at<float>(0, x));
      if (fy < tree_top) {  // sky: vertical gradient, faint clouds
        col = mix(sky_top, sky_low, fy / horizon) *
              (1.0f + 0.03f * patches.at<float>(y, x) + 0.2f * g);
      } else if (fy < horizon) {  // dark treeline
        col = tree * (0.8f + 0.3f * clumps.at<float>(y, x) + g);
      } else {
        const float p = patches.at<float>(y, x), k = clumps.at<float>(y, x);
        const float band = band_half * (1.0f + 0.4f * band_wave.at<float>(0, x));
        const bool on_trail = fy >= vanish && x >= xl && x <= xr && std::abs(fy - band_y) > band;
        const float sdx = (x - soil_x) / soil_a, sdy = (fy - soil_y) / soil_b;
        const bool on_soil =
            sdx * sdx + sdy * sdy + 0.35f * k + 0.6f * trail_tex.at<float>(y, x) < 1.0f;
        if (on_trail || on_soil) {
          // Dusty surface: texture, pebbles, and two faint ruts along the trail.
          const float q = hw > 0 ? std::abs(x - c) / hw : 0.0f;
          const float rut =
              on_trail ? 1.0f - 0.1f * std::exp(-std::pow((q - 0.45f) / 0.12f, 2.0f)) : 1.0f;
          col = (on_trail ? sand : soil) * (0.92f + 0.12f * trail_tex.at<float>(y, x) + g) *
                specks.at<float>(y, x) * rut;
          if (on_trail) canvas_trail_.at<std::uint8_t>(y, x) = 255;
        } else {  // grass: green/olive patches with brown clumps and blade streaks
          col =
              mix(mix(green, olive, clamp01(0.5f + 0.8f * p)), brown, smoothstep(1.4f * k - 0.1f));
          col *= 0.85f + 0.2f * blades.at<float>(y, x) + 0.15f * k + 1.5f * g;
        }
        col = mix(col, sky_low, haze);  // aerial perspective towards the horizon
      }
      canvas_.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(col[0]),
                                              cv::saturate_cast<std::uint8_t>(col[1]),
                                              cv::saturate_cast<std::uint8_t>(col[2]));
    }
  }

  // Hand-held sway: each angle is a sum of slow sinusoids with seeded phases, faded in after the
  // first frames so the sequence starts with the trail centred (where the detector learns it).
  double phase[8];
  for (double& ph : phase) ph = rng.uniform(0.0, kTwoPi);
  const cv::Matx33d k_can_inv = cv::Matx33d(f, 0, 0.5 * cw, 0, f, 0.5 * ch, 0, 0, 1).inv();
  for (int t = 0; t < options.frames; ++t) {
    const double env = smoothstep((t - 15) / 60.0f);
    const double s_yaw = 0.55 * std::sin(kTwoPi * t / 150 + phase[0]) +
                         0.3 * std::sin(kTwoPi * t / 89 + phase[1]) +
                         0.15 * std::sin(kTwoPi * t / 61 + phase[2]);
    const double s_roll =
        0.6 * std::sin(kTwoPi * t / 131 + phase[3]) + 0.4 * std::sin(kTwoPi * t / 71 + phase[4]);
    const double s_pitch =
        0.6 * std::sin(kTwoPi * t / 113 + phase[5]) + 0.4 * std::sin(kTwoPi * t / 67 + phase[6]);
    const double yaw = max_yaw * s_yaw * env, pitch = max_pitch * s_pitch * env,
                 roll = max_roll * s_roll * env;
    warps_.push_back(k_out * rotation(yaw, pitch, roll) * k_can_inv);
    gains_.push_back(1.0 + 0.05 * std::sin(kTwoPi * t / 173 + phase[7]));
  }
}

int DemoSequence::size() const {
  return options_.frames;
}

const DemoOptions& DemoSequence::options() const {
  return options_;
}

DemoFrame DemoSequence::frame(int index) const {
  if (index < 0 || index >= options_.frames)
    throw std::out_of_range("DemoSequence::frame: index out of range");
  DemoFrame out;
  const cv::Mat H(warps_[static_cast<std::size_t>(index)]);
  cv::warpPerspective(canvas_, out.bgr, H, options_.size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpPerspective(canvas_trail_, out.trail, H, options_.size, cv::INTER_NEAREST,
                      cv::BORDER_REPLICATE);
  // Sensor noise seeded by (seed, frame index) only, so frame(i) never depends on call order.
  cv::RNG rng((static_cast<std::uint64_t>(options_.seed) << 32) ^ (0x9E3779B9ull * (index + 1)));
  cv::Mat img, noise(options_.size, CV_16SC3);
  out.bgr.convertTo(img, CV_16SC3, gains_[static_cast<std::size_t>(index)]);
  rng.fill(noise, cv::RNG::UNIFORM, -5, 6);  // integers in [-5, 5], std ~3.2; 3x faster than NORMAL
  img += noise;
  img.convertTo(out.bgr, CV_8UC3);
  return out;
}

}  // namespace trailswarm::demo
