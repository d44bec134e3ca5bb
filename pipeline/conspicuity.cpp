#include "pipeline/conspicuity.hpp"

#include <algorithm>
#include <cmath>

#include "core/map.hpp"
#include "kernels/map_kernels.hpp"

namespace trailswarm {

ConspicuityStage::ConspicuityStage(const Config& config)
    : params_(config.conspicuity),
      processing_size_(config.frame.processing_width, config.frame.processing_height),
      map_size_(config.frame.map_width, config.frame.map_height) {
  int deepest = 0;
  for (int c : params_.centre_levels)
    for (int d : params_.surround_deltas) deepest = std::max(deepest, c + d);
  levels_ = deepest + 1;
  const cv::Size size = processing_size_;
  // Level 0 (the frame's own channels) is kept whole only if it is a centre level; otherwise
  // it is a ring of the five rows one level-1 row is filtered from.
  const bool level0_whole = std::find(params_.centre_levels.begin(), params_.centre_levels.end(),
                                      0) != params_.centre_levels.end();
  level0_source_row_.resize(level0_whole ? size.height : kRingRows);
  for (auto* pyramid : {&intensity_, &red_green_, &blue_yellow_}) {
    pyramid->resize(levels_);
    cv::Size s = size;
    for (int l = 0; l < levels_; ++l) {
      (*pyramid)[l].create(
          l == 0 ? cv::Size(s.width, static_cast<int>(level0_source_row_.size())) : s, CV_32F);
      s = cv::Size((s.width + 1) / 2, (s.height + 1) / 2);
    }
  }
  upsampled_.resize(levels_);
  difference_.resize(levels_);
  centre_to_map_.resize(levels_);
  auto resampling = [](cv::Size from, cv::Size to) {
    return kernels::make_resampling(from.width, from.height, to.width, to.height, 1);
  };
  for (int c : params_.centre_levels) {
    const cv::Size centre = intensity_[c].size();
    upsampled_[c].create(centre, CV_32F);
    difference_[c].create(centre, CV_32F);
    for (int d : params_.surround_deltas)
      surround_to_centre_.push_back(resampling(intensity_[c + d].size(), centre));
    centre_to_map_[c] = resampling(centre, map_size_);
  }
  at_map_size_.create(map_size_, CV_32F);
  std::size_t scratch = size.width;  // a level-0 row, for pyr_down
  for (const auto* plans : {&surround_to_centre_, &centre_to_map_})
    for (const kernels::Resampling& r : *plans) scratch = std::max(scratch, r.scratch_size());
  scratch_.resize(scratch);
}

void ConspicuityStage::compute(const cv::Mat& bgr, cv::Mat& intensity, cv::Mat& colour) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.size() == processing_size_);
  // Itti's colour floor: chromatic channels only where I > 0.1 max(I).
  int brightest = 0;
  for (int y = 0; y < bgr.rows; ++y)
    brightest = std::max(brightest, kernels::max_channel_sum(bgr.ptr<std::uint8_t>(y), bgr.cols));
  const float colour_floor = 0.1f * (static_cast<float>(brightest) / 3.0f / 255.0f);
  // Level 0 row by row, as level 1 needs it. In the ring, the five rows of one level-1 row are
  // distinct modulo five, so none evicts another and the level never leaves the cache; a whole
  // level 0 ends up complete, as level 1 asks for every row.
  std::fill(level0_source_row_.begin(), level0_source_row_.end(), -1);
  auto level0 = [&](int r) {  // the storage row of frame row r, computed on first use
    const int slot = r % static_cast<int>(level0_source_row_.size());
    if (level0_source_row_[slot] == r) return slot;
    kernels::itti_channels(bgr.ptr<std::uint8_t>(r), bgr.cols, colour_floor,
                           intensity_[0].ptr<float>(slot), red_green_[0].ptr<float>(slot),
                           blue_yellow_[0].ptr<float>(slot));
    level0_source_row_[slot] = r;
    return slot;
  };
  for (int y = 0; y < intensity_[1].rows; ++y) {
    int slots[5];
    for (int i = 0; i < 5; ++i) slots[i] = level0(kernels::reflect101(2 * y + i - 2, bgr.rows));
    for (auto* pyramid : {&intensity_, &red_green_, &blue_yellow_}) {
      const float* rows[5];
      for (int i = 0; i < 5; ++i) rows[i] = (*pyramid)[0].ptr<float>(slots[i]);
      kernels::pyr_down_row(rows, bgr.cols, scratch_.data(), (*pyramid)[1].ptr<float>(y),
                            (*pyramid)[1].cols);
    }
  }
  for (auto* pyramid : {&intensity_, &red_green_, &blue_yellow_})
    for (int l = 2; l < levels_; ++l)
      kernels::pyr_down(view((*pyramid)[l - 1]), scratch_.data(), span((*pyramid)[l]));

  intensity.create(map_size_, CV_32F);
  colour.create(map_size_, CV_32F);
  for (cv::Mat* m : {&intensity, &colour})  // (std::fill, not setTo: setTo allocates)
    for (int y = 0; y < m->rows; ++y) std::fill_n(m->ptr<float>(y), m->cols, 0.0f);
  // I(c,s) = |I(c) - I(s)|; RG(c,s) = |(R-G)(c) - (G-R)(s)| = |RG(c) + RG(s)|, same for BY.
  // Itti's opponent form responds to strongly coloured regions rather than colour contrast;
  // the contrast variant uses |RG(c) - RG(s)|.
  const float opponent_sign = params_.opponency == Opponency::kItti ? +1.0f : -1.0f;
  centre_surround_sum(intensity_, -1.0f, intensity);
  centre_surround_sum(red_green_, opponent_sign, colour);
  centre_surround_sum(blue_yellow_, opponent_sign, colour);
  kernels::minmax_normalise(span(intensity));
  kernels::minmax_normalise(span(colour));
}

void ConspicuityStage::centre_surround_sum(const std::vector<cv::Mat>& pyramid, float sign,
                                           cv::Mat& out) {
  auto plan = surround_to_centre_.begin();
  for (int c : params_.centre_levels) {
    for (int delta : params_.surround_deltas) {
      kernels::resample(view(pyramid[c + delta]), *plan++, scratch_.data(), span(upsampled_[c]));
      cv::Mat& diff = difference_[c];
      float lo = INFINITY, hi = -INFINITY;
      for (int y = 0; y < diff.rows; ++y)
        kernels::centre_surround(pyramid[c].ptr<float>(y), upsampled_[c].ptr<float>(y), sign,
                                 diff.ptr<float>(y), diff.cols, lo, hi);
      kernels::rescale_to_unit(span(diff), lo, hi);
      const float weight = params_.normalisation == Normalisation::kItti
                               ? kernels::itti_weight(view(diff), params_.local_max_threshold)
                               : 1.0f;
      if (diff.size() != map_size_)
        kernels::resample(view(diff), centre_to_map_[c], scratch_.data(), span(at_map_size_));
      kernels::accumulate_scaled(view(diff.size() == map_size_ ? diff : at_map_size_), weight,
                                 span(out));
    }
  }
}

}  // namespace trailswarm
