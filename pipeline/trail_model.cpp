#include "pipeline/trail_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "kernels/map_kernels.hpp"
#include "kernels/trail_kernels.hpp"
#include "pipeline/appearance.hpp"

namespace trailswarm {
namespace {

constexpr float kHistogramFloor = 1e-4f;  // of a normalised histogram: unseen bins are rare
constexpr float kMaxCueRatio = 5.0f;      // |log ratio| per cue, so one bin cannot dominate
constexpr float kMaxLogOdds = 8.0f;       // of the presence filter

float lerp(float a, float b, float t) {
  return a + (b - a) * t;
}

int top_row(const TrailShape& s) {
  return std::max(0, static_cast<int>(std::ceil(s.apex_y - 0.5f)));
}

// The pixels whose centres lie in [l, r): columns first .. end - 1, clipped to [0, w).
struct Columns {
  int first, end;
};
Columns columns(float l, float r, int w) {
  const int first = std::clamp(static_cast<int>(std::ceil(l - 0.5f)), 0, w);
  const int end = std::clamp(static_cast<int>(std::ceil(r - 0.5f)), first, w);
  return {first, end};
}

// Whether a hue-saturation bin (AppearanceModel::bin_indices) holds the colours of green
// vegetation: hues from yellow-green to blue-green (60-150 degrees), not grey. Dry grass, earth
// and gravel lie below 60 degrees and are not counted.
bool is_vegetation_bin(int bin) {
  const int hue = bin / AppearanceModel::kSaturationBins;
  const int saturation = bin % AppearanceModel::kSaturationBins;
  return hue >= 2 && hue <= 4 && saturation >= 1;
}

// The median's edges move at most this far from its strip (map pixels): it is narrower than
// the trail.
constexpr int kMedianEdgeRadius = 3;

// Room for every edge of a trail of h rows, so that no frame allocates.
void reserve_rows(TrailEstimate& e, int h) {
  for (auto* edge : {&e.left, &e.right, &e.median_left, &e.median_right}) edge->reserve(h);
}

float sigmoid(float z) {
  return 1 / (1 + std::exp(-z));
}

}  // namespace

TrailCues::TrailCues(cv::Size processing, cv::Size map)
    : to_map_(
          kernels::make_resampling(processing.width, processing.height, map.width, map.height, 1)),
      scratch_(to_map_.scratch_size()) {
  grey_.create(processing, CV_32F);
  square_.create(processing, CV_32F);
  grey_mean_.create(map, CV_32F);
  square_mean_.create(map, CV_32F);
}

void TrailCues::compute(const cv::Mat& processing, const cv::Mat& map_bgr, const cv::Mat& map_bins,
                        cv::Mat& cues) {
  for (int y = 0; y < processing.rows; ++y)
    kernels::grey_and_square(processing.ptr<std::uint8_t>(y), processing.cols, grey_.ptr<float>(y),
                             square_.ptr<float>(y));
  kernels::resample(view(grey_), to_map_, scratch_.data(), span(grey_mean_));
  kernels::resample(view(square_), to_map_, scratch_.data(), span(square_mean_));
  const int h = map_bgr.rows;
  cues.create(map_bgr.size(), CV_8UC4);
  for (int y = 0; y < h; ++y)
    kernels::trail_cue_row(grey_mean_.ptr<float>(y), grey_mean_.ptr<float>(std::max(0, y - 1)),
                           grey_mean_.ptr<float>(std::min(h - 1, y + 1)),
                           square_mean_.ptr<float>(y), map_bgr.ptr<std::uint8_t>(y),
                           map_bins.ptr<std::uint8_t>(y), map_bgr.cols, cues.ptr<std::uint8_t>(y));
}

TrailModel::TrailModel(const Config& config, int map_width, int map_height)
    : params_(config.trail), w_(map_width), h_(map_height) {
  for (std::size_t f = 0; f < kHistogramBins.size(); ++f)
    for (Histograms* hist : {&trail_, &background_, &frame_trail_, &frame_background_})
      (*hist)[f].assign(kHistogramBins[f], 0.0f);
  lut_.resize(kAllBins);
  prefix_.resize(static_cast<std::size_t>(w_ + 1) * h_);
  evidence_.create(h_, w_, CV_32F);
  region_.create(h_, w_, CV_8U);
  outside_.create(h_, w_, CV_8U);
  scratch_.create(h_, w_, CV_8U);
  initial_.resize(4 * static_cast<std::size_t>(h_));
  // The cold start's samples, in the order tried: the bottom centre; with the layout prior, a
  // narrower one there (trail.cold_start_narrow: a narrow trail whose first sample took in the
  // vegetation beside it) and either side (trail.cold_start_sides: a camera turned away from the
  // trail), a side's fit kept only when it beats the others by trail.side_margin.
  samples_.push_back({0.5f, kLayoutHalfWidth, 0.0f});
  const bool layout = params_.cold_start == TrailColdStart::kLayout;
  if (layout && params_.cold_start_narrow > 0)
    samples_.push_back({0.5f, params_.cold_start_narrow, 0.0f});
  if (layout && params_.cold_start_sides)
    for (const float centre : {0.25f, 0.75f})
      samples_.push_back({centre, kLayoutHalfWidth, params_.side_margin});
  const int states = 2 * params_.edge_radius + 1;
  dp_value_.resize(static_cast<std::size_t>(h_) * states);
  dp_choice_.resize(static_cast<std::size_t>(h_) * states);
  // The re-search grid: bottoms and apexes across the map, three widths, two apex heights.
  const float fw = static_cast<float>(w_), fh = static_cast<float>(h_);
  for (float bottom : {0.2f, 0.35f, 0.5f, 0.65f, 0.8f})
    for (float width : {0.15f, 0.3f, 0.5f})
      for (float apex : {0.2f, 0.35f, 0.5f, 0.65f, 0.8f})
        for (float height : {0.3f, 0.5f})
          grid_.push_back({bottom * fw, width * fw, apex * fw, height * fh, 0.1f * width * fw, 0});
  candidates_.reserve(grid_.size() + params_.tracked);
  ranked_.reserve(candidates_.capacity());
  tracked_.reserve(params_.tracked);
  kept_fit_.tracked.reserve(params_.tracked);
  reserve_rows(kept_fit_.estimate, h_);
  kept_fit_.region.create(h_, w_, CV_8U);
  kept_fit_.evidence.create(h_, w_, CV_32F);
  warped_.reserve(params_.tracked);
  reset();
}

void TrailModel::forget() {
  learned_ = false;
  for (Histograms* hist : {&trail_, &background_})
    for (auto& bins : *hist) std::fill(bins.begin(), bins.end(), 0.0f);
}

void TrailModel::reset() {
  forget();
  absent_frames_ = confirming_frames_ = 0;
  has_previous_ = false;
  previous_shape_ = TrailShape{};
  presence_log_odds_ = 0;
  tracked_.clear();
  estimate_ = TrailEstimate{};  // (reset() is also the constructor's last step)
  reserve_rows(estimate_, h_);
  region_.setTo(0);
  evidence_.setTo(0);
}

TrailShape TrailModel::clamp(TrailShape s) const {
  const float fw = static_cast<float>(w_), fh = static_cast<float>(h_);
  const float min_rows = std::max(5.0f, 0.15f * fh);
  s.bottom_half_width = std::clamp(s.bottom_half_width, 1.0f, 1.5f * fw);
  s.apex_half_width = std::clamp(s.apex_half_width, 0.5f, s.bottom_half_width);
  s.apex_y = std::clamp(s.apex_y, 0.0f, fh - min_rows);
  s.apex_x = std::clamp(s.apex_x, -0.25f * fw, 1.25f * fw);
  // The bottom edge of the shape overlaps the map's by at least a pixel.
  s.bottom_x = std::clamp(s.bottom_x, 1 - s.bottom_half_width, fw - 1 + s.bottom_half_width);
  s.bend = std::clamp(s.bend, -0.5f * fw, 0.5f * fw);
  return s;
}

float TrailModel::score(const TrailShape& s) const {
  return kernels::shape_sum(prefix_.data(), w_, h_, top_row(s), s);
}

TrailShape TrailModel::refine(TrailShape s, float& best) const {
  const float unit = static_cast<float>(w_) / 160;
  std::array<float, 6> step = {4 * unit, 4 * unit, 4 * unit, 4 * unit, 1 * unit, 4 * unit};
  auto parameter = [](TrailShape& t, int i) -> float& {
    float* p[] = {&t.bottom_x, &t.bottom_half_width, &t.apex_x,
                  &t.apex_y,   &t.apex_half_width,   &t.bend};
    return *p[i];
  };
  // A sweep tries the 12 moves (parameter i, down then up) in turn and takes each that raises the
  // score. Two kinds of trial are known to fail without scoring them, so skipping them keeps the
  // result: the shape just left (the move back after a move down); and, in a sweep without a move
  // so far, every move after the previous sweep's last one, as it was tried from this very shape.
  const auto same = [](const TrailShape& a, const TrailShape& b) {
    return std::memcmp(&a, &b, sizeof(TrailShape)) == 0;
  };
  for (int pass = 0; pass < params_.refine_passes; ++pass) {
    int last_move = 12;  // the previous sweep's last move; none yet this pass
    for (int sweep = 0; sweep < 3; ++sweep) {
      int move = -1;  // this sweep's last move
      TrailShape left = s;
      for (int k = 0; k < 12 && (move >= 0 || k <= last_move); ++k) {
        TrailShape trial = s;
        parameter(trial, k / 2) += (k % 2 ? 1.0f : -1.0f) * step[k / 2];
        trial = clamp(trial);
        if (move >= 0 && same(trial, left)) continue;
        const float v = score(trial);
        if (v > best) {
          best = v;
          left = s;
          s = trial;
          move = k;
        }
      }
      if (move < 0) break;
      last_move = move;
    }
    for (float& st : step) st *= 0.5f;
  }
  return s;
}

TrailShape TrailModel::warp(const TrailShape& s, const cv::Matx33d& h) const {
  // Pixel centres are at x + 0.5 here and at x in the homography's map coordinates.
  auto map = [&](float x, float y) {
    const cv::Vec3d p = h * cv::Vec3d(x - 0.5, y - 0.5, 1);
    return cv::Point2f(static_cast<float>(p[0] / p[2] + 0.5),
                       static_cast<float>(p[1] / p[2] + 0.5));
  };
  const float fh = static_cast<float>(h_);
  // The centreline half way up (t = 1/2), where it lies bend off the chord from bottom to apex.
  const float mid_x = 0.5f * (s.bottom_x + s.apex_x) + s.bend, mid_y = 0.5f * (fh + s.apex_y);
  const cv::Point2f bl = map(s.bottom_x - s.bottom_half_width, fh),
                    br = map(s.bottom_x + s.bottom_half_width, fh),
                    al = map(s.apex_x - s.apex_half_width, s.apex_y),
                    ar = map(s.apex_x + s.apex_half_width, s.apex_y);
  const cv::Point2f centre = map(mid_x, mid_y);
  // Each warped edge, extended to the bottom edge of the map.
  auto at_bottom = [&](cv::Point2f bottom, cv::Point2f apex) {
    const float dy = bottom.y - apex.y;
    return std::fabs(dy) < 1e-3f ? bottom.x : apex.x + (bottom.x - apex.x) * (fh - apex.y) / dy;
  };
  const float left = at_bottom(bl, al), right = at_bottom(br, ar);
  TrailShape out;
  out.bottom_x = 0.5f * (left + right);
  out.bottom_half_width = 0.5f * std::fabs(right - left);
  out.apex_x = 0.5f * (al.x + ar.x);
  out.apex_y = 0.5f * (al.y + ar.y);
  out.apex_half_width = 0.5f * std::fabs(ar.x - al.x);
  out.bend = centre.x - 0.5f * (out.bottom_x + out.apex_x);
  return clamp(out);
}

std::array<int, 2> TrailModel::count(const cv::Mat& cues, const cv::Mat& inside_mask,
                                     Histograms& inside, const cv::Mat& outside_mask,
                                     Histograms& outside) {
  // Integer counts, exact as the float histograms' own are (below 2^24), without a branch on the
  // masks: every pixel adds to one of three tallies (inside, outside, neither), each in two copies
  // taking alternate columns, so a run of pixels in one bin does not wait on each increment.
  std::array<std::array<std::uint32_t, kAllBins>, 6> counts{};
  for (int y = 0; y < cues.rows; ++y) {
    const std::uint8_t* c = cues.ptr<std::uint8_t>(y);
    const std::uint8_t* in = inside_mask.ptr<std::uint8_t>(y);
    const std::uint8_t* out = outside_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < cues.cols; ++x) {
      const int tally = in[x] ? 0 : out[x] ? 2 : 4;
      auto& copy = counts[tally + (x & 1)];
      for (int b : all_bins(c + 4 * x)) ++copy[b];
    }
  }
  std::array<int, 2> pixels{};
  for (int which = 0; which < 2; ++which) {
    Histograms& h = which == 0 ? inside : outside;
    const auto& even = counts[2 * which];
    const auto& odd = counts[2 * which + 1];
    int first = 0;
    for (auto& bins : h) {
      for (std::size_t b = 0; b < bins.size(); ++b)
        bins[b] = static_cast<float>(even[first + b] + odd[first + b]);
      first += static_cast<int>(bins.size());
    }
    // Each pixel is in one bin of the first histogram.
    for (std::size_t b = 0; b < h[0].size(); ++b)
      pixels[which] += static_cast<int>(even[b] + odd[b]);
    normalise(h);
  }
  return pixels;
}

void TrailModel::normalise(Histograms& h) {
  for (auto& bins : h) {
    float total = 0;
    for (float b : bins) total += b;
    if (total > 0)
      for (float& b : bins) b /= total;
  }
}

void TrailModel::summarise_saliency(const cv::Mat& saliency) {
  double peak = 0;
  cv::minMaxLoc(saliency, nullptr, &peak);
  pheromone_scale_ = peak > 0 ? params_.pheromone_weight / static_cast<float>(peak) : 0;
  // The total as four running sums, over the pixels x mod 4, added at the end: one running sum
  // waits on each add in turn, four overlap. (Not one sum's order, so the total's last bits can
  // differ from a single sum's; the same on every target and thread count.)
  double part[4] = {};
  for (int y = 0; y < h_; ++y) {
    const float* s = saliency.ptr<float>(y);
    int x = 0;
    for (; x + 4 <= w_; x += 4)
      for (int k = 0; k < 4; ++k) part[k] += s[x + k];
    for (; x < w_; ++x) part[x % 4] += s[x];
  }
  saliency_total_ = (part[0] + part[1]) + (part[2] + part[3]);
}

void TrailModel::build_evidence(const Inputs& in, const Histograms& trail,
                                const Histograms& background) {
  float* ratio = lut_.data();
  for (std::size_t f = 0; f < trail.size(); ++f)
    for (std::size_t b = 0; b < trail[f].size(); ++b)
      *ratio++ = std::clamp(
          std::log((trail[f][b] + kHistogramFloor) / (background[f][b] + kHistogramFloor)),
          -kMaxCueRatio, kMaxCueRatio);
  const float field = params_.field_weight;
  for (int y = 0; y < h_; ++y) {
    const std::uint8_t* c = in.cues.ptr<std::uint8_t>(y);
    const float* s = in.saliency.ptr<float>(y);
    const float* f = in.field.ptr<float>(y);
    const std::uint8_t* v = in.vehicle.empty() ? nullptr : in.vehicle.map().ptr<std::uint8_t>(y);
    float* e = evidence_.ptr<float>(y);
    const float* above = y > 0 ? evidence_.ptr<float>(y - 1) : nullptr;
    for (int x = 0; x < w_; ++x) {
      const std::array<int, 2> b = all_bins(c + 4 * x);
      const float ratio = lut_[b[0]] + lut_[b[1]];
      // Under the vehicle the trail is taken to continue as it enters it: each masked pixel
      // repeats the evidence above it, so the shape's width there follows the visible rows.
      e[x] = v && v[x] ? (above ? above[x] : 0.0f)
                       : params_.cue_weight * ratio + pheromone_scale_ * s[x] + field * f[x] +
                             params_.bias;
    }
  }
  kernels::row_prefix_sums(view(evidence_), prefix_.data());
}

TrailShape TrailModel::search(const std::vector<TrailShape>& seeds) {
  candidates_.assign(seeds.begin(), seeds.end());
  candidates_.insert(candidates_.end(), grid_.begin(), grid_.end());
  ranked_.clear();
  for (std::size_t i = 0; i < candidates_.size(); ++i)
    ranked_.push_back({score(candidates_[i]), static_cast<int>(i)});
  // Best first; ties to the earlier candidate (the tracked ones come first).
  std::sort(ranked_.begin(), ranked_.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  tracked_.clear();
  TrailShape best;
  float best_score = -INFINITY;
  const int keep = std::min<int>(params_.tracked, static_cast<int>(ranked_.size()));
  for (int k = 0; k < keep; ++k) {
    float v = ranked_[k].first;
    const TrailShape s = refine(candidates_[ranked_[k].second], v);
    tracked_.push_back(s);
    if (v > best_score) {
      best_score = v;
      best = s;
    }
  }
  return best;
}

void TrailModel::refine_edges() {
  TrailEstimate& e = estimate_;
  e.top_row = top_row(e.shape);
  const int n = h_ - e.top_row;
  float* left = initial_.data();
  float* right = initial_.data() + h_;
  for (int k = 0; k < n; ++k) {
    const kernels::RowSpan r = kernels::row_span(e.shape, h_, e.top_row + k);
    left[k] = r.centre - r.half_width;
    right[k] = r.centre + r.half_width;
  }
  e.left.resize(n);
  e.right.resize(n);
  const float* prefix = prefix_.data() + static_cast<std::ptrdiff_t>(e.top_row) * (w_ + 1);
  kernels::refine_edge(prefix, w_, n, left, params_.edge_radius, 1, params_.edge_step_cost,
                       params_.edge_offset_cost, -1, dp_value_.data(), dp_choice_.data(),
                       e.left.data());
  kernels::refine_edge(prefix, w_, n, right, params_.edge_radius, 1, params_.edge_step_cost,
                       params_.edge_offset_cost, 1, dp_value_.data(), dp_choice_.data(),
                       e.right.data());
  for (int k = 0; k < n; ++k)
    if (e.left[k] > e.right[k]) e.left[k] = e.right[k] = 0.5f * (e.left[k] + e.right[k]);
}

void TrailModel::find_median() {
  TrailEstimate& e = estimate_;
  e.median_left.clear();
  e.median_right.clear();
  const int n = static_cast<int>(e.left.size());
  if (!params_.median || n == 0) return;
  const float* prefix = prefix_.data() + static_cast<std::ptrdiff_t>(e.top_row) * (w_ + 1);
  auto row_prefix = [&](int k) { return prefix + static_cast<std::ptrdiff_t>(k) * (w_ + 1); };
  // A strip at a fixed share of each row's span: its centre offset and half-width as shares of
  // the row's half-width; the one whose pixels hold the least evidence.
  struct Span {
    float l, r;
  };
  auto strip = [&](int k, float offset, float width) {
    const float half = 0.5f * (e.right[k] - e.left[k]), middle = e.left[k] + half * (1 + offset);
    return Span{middle - width * half, middle + width * half};
  };
  float best_sum = INFINITY, best_offset = 0, best_width = 0;
  for (const float offset : {-0.3f, -0.15f, 0.0f, 0.15f, 0.3f})
    for (const float width : {0.1f, 0.15f, 0.2f, 0.3f, 0.4f}) {
      float sum = 0;
      for (int k = 0; k < n; ++k) {
        const Span s = strip(k, offset, width);
        sum += kernels::span_sum(row_prefix(k), w_, s.l, s.r);
      }
      if (sum < best_sum) {
        best_sum = sum;
        best_offset = offset;
        best_width = width;
      }
    }
  // Its two edges refined row by row like the trail's: left of the median's left edge and right
  // of its right edge is trail, so they take the signs of the trail's right and left edges.
  float* left = initial_.data() + 2 * static_cast<std::ptrdiff_t>(h_);
  float* right = left + h_;
  for (int k = 0; k < n; ++k) {
    const Span s = strip(k, best_offset, best_width);
    left[k] = s.l;
    right[k] = s.r;
  }
  e.median_left.resize(n);
  e.median_right.resize(n);
  const int radius = std::min(params_.edge_radius, kMedianEdgeRadius);
  kernels::refine_edge(prefix, w_, n, left, radius, 1, params_.edge_step_cost,
                       params_.edge_offset_cost, 1, dp_value_.data(), dp_choice_.data(),
                       e.median_left.data());
  kernels::refine_edge(prefix, w_, n, right, radius, 1, params_.edge_step_cost,
                       params_.edge_offset_cost, -1, dp_value_.data(), dp_choice_.data(),
                       e.median_right.data());
  double sum = 0, area = 0;
  for (int k = 0; k < n; ++k) {
    float& l = e.median_left[k];
    float& r = e.median_right[k];
    l = std::max(l, e.left[k]);
    r = std::max(l, std::min(r, e.right[k]));
    sum += kernels::span_sum(row_prefix(k), w_, l, r);
    area += r - l;
  }
  // Kept only when it looks like the background: a median of trail-coloured pixels is trail.
  if (area < 1 || sum > -params_.median_contrast * area) {
    e.median_left.clear();
    e.median_right.clear();
  }
}

void TrailModel::make_region(const EgoMask& vehicle) {
  fill_bytes(region_, 0);
  const TrailEstimate& e = estimate_;
  for (int k = 0; k < static_cast<int>(e.left.size()); ++k) {
    const Columns c = columns(e.left[k], e.right[k], w_);
    std::uint8_t* row = region_.ptr<std::uint8_t>(e.top_row + k);
    std::fill(row + c.first, row + c.end, 255);
    if (e.median_left.empty()) continue;
    const Columns m = columns(e.median_left[k], e.median_right[k], w_);
    std::fill(row + m.first, row + m.end, 0);
  }
  vehicle.clear(region_);
}

int TrailModel::measure_cues(const cv::Mat& cues, const cv::Mat& saliency,
                             const TrailShape& predicted) {
  TrailEstimate& e = estimate_;
  double inside = 0, flank = 0, inside_texture = 0, flank_texture = 0, on_trail = 0;
  // Row spans shared with the previous shape moved with the camera.
  struct Overlap {
    const TrailShape& shape;
    double shared = 0, joint = 0;
    void add(Columns in, int h, int w, int y) {
      if (y < top_row(shape)) return;
      const kernels::RowSpan p = kernels::row_span(shape, h, y);
      const Columns q = columns(p.centre - p.half_width, p.centre + p.half_width, w);
      shared += std::max(0, std::min(in.end, q.end) - std::max(in.first, q.first));
      joint += std::max(in.end, q.end) - std::min(in.first, q.first);
    }
    float iou() const { return joint > 0 ? static_cast<float>(shared / joint) : 0.0f; }
  } moved{predicted};
  int inside_n = 0, flank_n = 0;
  // Colour counts in two copies taking alternate columns (as count's), summed when read.
  using ColourCounts = std::array<std::array<std::uint32_t, TrailCues::kColourBins>, 2>;
  ColourCounts colours{}, flank_colours{};
  auto counted = [](const ColourCounts& h, int b) { return static_cast<float>(h[0][b] + h[1][b]); };
  for (int k = 0; k < static_cast<int>(e.left.size()); ++k) {
    const int y = e.top_row + k;
    const float l = e.left[k], r = e.right[k];
    const float margin = std::max(2.0f, 0.5f * (r - l));
    const std::uint8_t* c = cues.ptr<std::uint8_t>(y);
    const float* ev = evidence_.ptr<float>(y);
    const float* s = saliency.ptr<float>(y);
    auto add = [&](Columns span, double& sum, double& texture, int& n, auto& histogram) {
      for (int x = span.first; x < span.end; ++x) {
        sum += ev[x];
        texture += c[4 * x + 2];
        ++histogram[x & 1][c[4 * x]];
      }
      n += span.end - span.first;
    };
    const Columns in = columns(l, r, w_);
    add(in, inside, inside_texture, inside_n, colours);
    add(columns(l - margin, l, w_), flank, flank_texture, flank_n, flank_colours);
    add(columns(r, r + margin, w_), flank, flank_texture, flank_n, flank_colours);
    for (int x = in.first; x < in.end; ++x) on_trail += s[x];
    if (has_previous_) moved.add(in, h_, w_, y);
  }
  auto mean = [](double sum, int n) { return n > 0 ? static_cast<float>(sum / n) : 0.0f; };
  const Columns bottom =
      e.left.empty() ? Columns{0, 0} : columns(e.left.back(), e.right.back(), w_);
  float agreement = 0, similarity = 0, vegetation = 0, flank_vegetation = 0;
  for (int b = 0; b < TrailCues::kColourBins && inside_n > 0; ++b) {
    const float share = counted(colours, b) / static_cast<float>(inside_n);
    const float flank_share =
        flank_n > 0 ? counted(flank_colours, b) / static_cast<float>(flank_n) : 0.0f;
    if (learned_) {
      float learned = 0;  // the learned trail's share of colour b, at any brightness
      for (int l = 0; l < TrailCues::kLevels; ++l) learned += trail_[0][b * TrailCues::kLevels + l];
      agreement += std::sqrt(share * learned);
    }
    similarity += std::sqrt(share * flank_share);
    if (is_vegetation_bin(b)) {
      vegetation += share;
      flank_vegetation += flank_share;
    }
  }
  e.cues = {mean(inside, inside_n) - mean(flank, flank_n),
            mean(flank_texture, flank_n) - mean(inside_texture, inside_n),
            saliency_total_ > 0 ? static_cast<float>(on_trail / saliency_total_) : 0.0f,
            moved.iou(),
            static_cast<float>(bottom.end - bottom.first) / static_cast<float>(w_),
            agreement,
            mean(inside, inside_n),
            learned_ ? 1.0f : 0.0f,
            similarity,
            vegetation,
            flank_n > 0 ? flank_vegetation - vegetation : 0.0f};
  return inside_n;
}

void TrailModel::cold_start(const Inputs& in, const LayoutSample& sample) {
  if (params_.cold_start == TrailColdStart::kPheromone) {
    // Where the p-ants laid pheromone against where they laid none.
    cv::Mat& inside = scratch_;
    for (int y = 0; y < h_; ++y) {
      const float* s = in.saliency.ptr<float>(y);
      std::uint8_t* i = inside.ptr<std::uint8_t>(y);
      std::uint8_t* o = outside_.ptr<std::uint8_t>(y);
      for (int x = 0; x < w_; ++x) {
        i[x] = s[x] > 0 ? 255 : 0;
        o[x] = s[x] > 0 ? 0 : 255;
      }
    }
    in.vehicle.clear(inside);
    in.vehicle.clear(outside_);
    count(in.cues, inside, frame_trail_, outside_, frame_background_);
    return;
  }
  // Where a trail most often is (the bottom centre, or centre * w) against what lies beside and
  // above it. The trail's sample is narrower than most trails (a half-width of 0.25 w at the
  // bottom, 0.08 w at mid-height) and the background begins 0.05 w beyond it: a sample as wide as
  // 0.3 w took in the grass beside the demo's trail (0.2 w), and the shape then covered all the
  // grass in front of the camera; on YCOR both give the same figures (docs/model.md, section 10).
  cv::Mat& inside = scratch_;
  fill_bytes(inside, 0);
  fill_bytes(outside_, 0);
  const float fw = static_cast<float>(w_), fh = static_cast<float>(h_);
  for (int y = 0; y < h_; ++y) {
    const float t = (fh - (static_cast<float>(y) + 0.5f)) / (0.5f * fh);  // 0 bottom, 1 at h/2
    const float half = lerp(sample.bottom_half_width, 0.08f, t) * fw;
    std::uint8_t* in = inside.ptr<std::uint8_t>(y);
    std::uint8_t* out = outside_.ptr<std::uint8_t>(y);
    for (int x = 0; x < w_; ++x) {
      const float d = std::fabs(static_cast<float>(x) + 0.5f - sample.centre * fw);
      in[x] = t <= 1 && d < half ? 255 : 0;
      out[x] = t > 1.2f || d > half + 0.05f * fw ? 255 : 0;
    }
  }
  in.vehicle.clear(inside);
  in.vehicle.clear(outside_);
  count(in.cues, inside, frame_trail_, outside_, frame_background_);
}

void TrailModel::surroundings(const EgoMask& vehicle) {
  // outside_: every pixel more than learning_margin pixels from the region.
  const int m = params_.learning_margin;
  fill_bytes(outside_, 255);
  const TrailEstimate& e = estimate_;
  for (int k = 0; k < static_cast<int>(e.left.size()); ++k) {
    const int y = e.top_row + k;
    const Columns c =
        columns(e.left[k] - static_cast<float>(m), e.right[k] + static_cast<float>(m), w_);
    for (int row = std::max(0, y - m); row <= std::min(h_ - 1, y + m); ++row) {
      std::uint8_t* out = outside_.ptr<std::uint8_t>(row);
      std::fill(out + c.first, out + c.end, 0);
    }
  }
  // A median is background too, away from its edges.
  for (int k = 0; k < static_cast<int>(e.median_left.size()); ++k) {
    const Columns c = columns(e.median_left[k] + static_cast<float>(m),
                              e.median_right[k] - static_cast<float>(m), w_);
    std::uint8_t* out = outside_.ptr<std::uint8_t>(e.top_row + k);
    std::fill(out + c.first, out + c.end, 255);
  }
  vehicle.clear(outside_);
}

void TrailModel::fit_own_appearance(const Inputs& in, const LayoutSample& sample) {
  cold_start(in, sample);
  build_evidence(in, frame_trail_, frame_background_);
  estimate_.shape = search(warped_);
  refine_edges();
  find_median();
  make_region(in.vehicle);
  surroundings(in.vehicle);
  count(in.cues, region_, frame_trail_, outside_, frame_background_);
  build_evidence(in, frame_trail_, frame_background_);
  estimate_.shape = search(tracked_);  // (search copies its seeds before it replaces tracked_)
}

void TrailModel::keep_fit() {
  kept_fit_.estimate = estimate_;
  kept_fit_.tracked = tracked_;
  region_.copyTo(kept_fit_.region);
  evidence_.copyTo(kept_fit_.evidence);
}

void TrailModel::restore_fit() {
  estimate_ = kept_fit_.estimate;
  tracked_ = kept_fit_.tracked;
  kept_fit_.region.copyTo(region_);
  kept_fit_.evidence.copyTo(evidence_);
}

float TrailModel::judge(const Inputs& in, const TrailShape& predicted) {
  refine_edges();
  find_median();
  make_region(in.vehicle);
  const int interior = measure_cues(in.cues, in.saliency, predicted);
  // A frame without any structure, or whose best shape holds no pixel, shows no trail.
  if (in.featureless || interior == 0) return -kMaxLogOdds;
  const auto& c = estimate_.cues;
  const TrailConfig& p = params_;
  const float z = p.presence_bias + p.presence_contrast * c[0] + p.presence_texture * c[1] +
                  p.presence_pheromone * c[2] + p.presence_overlap * c[3] +
                  p.presence_bottom * c[4] + p.presence_agreement * c[5] +
                  p.presence_interior * c[6] + p.presence_learned * c[7] +
                  p.presence_similarity * c[8] + p.presence_vegetation * c[9] +
                  p.presence_greener_flanks * c[10];
  return p.presence_memory * presence_log_odds_ + z;
}

const TrailEstimate& TrailModel::update(const Inputs& in) {
  TrailEstimate& e = estimate_;
  summarise_saliency(in.saliency);
  // The previous frame's shapes, moved with the camera, seed the search.
  warped_.clear();
  if (params_.tracking)
    for (const TrailShape& s : tracked_) warped_.push_back(warp(s, in.homography));
  const TrailShape predicted = warp(previous_shape_, in.homography);
  const auto clip = [](float log_odds) { return std::clamp(log_odds, -kMaxLogOdds, kMaxLogOdds); };
  float log_odds = -INFINITY;
  if (learned_) {
    build_evidence(in, trail_, background_);
    e.shape = search(warped_);
    log_odds = judge(in, predicted);
    if (params_.research_presence > 0 && sigmoid(clip(log_odds)) < params_.presence_threshold) {
      // Judged as a cold start would judge it (no learned colours to agree with).
      keep_fit();
      learned_ = false;
      fit_own_appearance(in, samples_[0]);
      const float own = judge(in, predicted);
      learned_ = true;
      if (sigmoid(clip(own)) >= params_.research_presence) {
        log_odds = own;
        forget();  // and learn the new appearance once confirmed, as a first one
        confirming_frames_ = 0;
      } else {
        restore_fit();
      }
    }
  } else {
    // No model yet: the frame's own appearance, from the cold start's samples in turn while no
    // trail is judged present; a later sample's fit is kept only when its presence log-odds beat
    // the best so far by its margin.
    const int samples = static_cast<int>(samples_.size());
    int best = 0, last = 0;
    float best_score = -INFINITY;  // the log-odds less the sample's margin
    for (int k = 0; k < samples; ++k) {
      if (k > 0 && sigmoid(clip(log_odds)) >= params_.presence_threshold) break;
      fit_own_appearance(in, samples_[k]);
      last = k;
      const float candidate = judge(in, predicted);
      const float score = candidate - samples_[k].margin;
      if (score <= best_score) continue;
      best_score = score;
      log_odds = candidate;
      best = k;
      if (k + 1 < samples) keep_fit();
    }
    if (best != last) restore_fit();  // the last fit is not the one kept
  }
  presence_log_odds_ = clip(log_odds);
  e.presence = sigmoid(presence_log_odds_);
  e.present = e.presence >= params_.presence_threshold;
  const auto& c = e.cues;
  const TrailConfig& p = params_;
  e.answer =
      sigmoid(p.answer_bias + p.answer_contrast * c[0] + p.answer_pheromone * c[2] +
              p.answer_bottom * c[4] + p.answer_similarity * c[8] + p.answer_vegetation * c[9]);
  // A model learned from what is no longer in view (or was never a trail) is forgotten after a
  // while, so that the next trail is looked for afresh.
  absent_frames_ = e.present ? 0 : absent_frames_ + 1;
  confirming_frames_ =
      e.present && e.presence >= params_.confirm_presence ? confirming_frames_ + 1 : 0;
  if (absent_frames_ >= params_.forget_after) forget();
  has_previous_ = true;
  previous_shape_ = e.shape;
  return e;
}

void TrailModel::weigh_outside(const cv::Mat& map, float weight, cv::Mat& out) const {
  out.create(map.size(), CV_32F);
  if (!estimate_.present) {
    map.copyTo(out);
    return;
  }
  for (int y = 0; y < h_; ++y) {
    const float* in = map.ptr<float>(y);
    const std::uint8_t* inside = region_.ptr<std::uint8_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < w_; ++x) o[x] = in[x] * (inside[x] ? 1.0f : weight);
  }
}

void TrailModel::learn(const cv::Mat& cues, const EgoMask& vehicle) {
  // A first appearance is learned only from a trail seen for a few frames in a row, not from a
  // single frame that looked like one.
  if (!learned_ && confirming_frames_ < params_.confirm_frames) return;
  surroundings(vehicle);
  // Nothing to learn from without both a trail and something beside it.
  const std::array<int, 2> pixels = count(cues, region_, frame_trail_, outside_, frame_background_);
  if (pixels[0] == 0 || pixels[1] == 0) return;
  const float rate = learned_ ? params_.learning_rate : 1.0f;
  for (std::size_t f = 0; f < trail_.size(); ++f)
    for (std::size_t b = 0; b < trail_[f].size(); ++b) {
      trail_[f][b] = lerp(trail_[f][b], frame_trail_[f][b], rate);
      background_[f][b] = lerp(background_[f][b], frame_background_[f][b], rate);
    }
  learned_ = true;
}

}  // namespace trailswarm
