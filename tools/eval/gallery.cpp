#include "tools/eval/gallery.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace trailswarm::eval {
namespace {

void outline(cv::Mat& image, const cv::Mat& mask, const cv::Scalar& colour) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(image, contours, -1, colour, 2);
}

cv::Mat panels(const cv::Mat& frame, const cv::Mat& trail, const MethodFrame& method) {
  const cv::Scalar red(0, 0, 255), green(0, 200, 0), yellow(0, 230, 230);
  cv::Mat view = frame.clone();
  view.setTo(red, method.blob);
  cv::addWeighted(frame, 0.5, view, 0.5, 0, view);
  outline(view, trail, green);
  outline(view, method.region, yellow);
  outline(view, method.blob, red);
  if (method.heading) {
    const double heading = *method.heading * CV_PI / 180;
    const cv::Point2d base(0.5 * frame.cols, frame.rows - 1.0);
    cv::arrowedLine(view, base,
                    base + 0.3 * frame.rows * cv::Point2d(std::sin(heading), -std::cos(heading)),
                    yellow, 2, cv::LINE_AA, 0, 0.12);
  }
  cv::Mat truth;
  cv::cvtColor(trail, truth, cv::COLOR_GRAY2BGR);
  outline(truth, method.region, yellow);
  outline(truth, method.blob, red);
  cv::Mat heat = cv::Mat::zeros(frame.size(), CV_8UC3);
  if (method.maps) {
    cv::Mat field8, resized;
    method.maps->field.convertTo(field8, CV_8U, 255);
    cv::resize(field8, resized, frame.size(), 0, 0, cv::INTER_NEAREST);
    cv::applyColorMap(resized, heat, cv::COLORMAP_JET);
  }
  outline(heat, method.region, yellow);
  outline(heat, method.blob, cv::Scalar(255, 255, 255));
  cv::Mat out;
  cv::hconcat(std::vector<cv::Mat>{view, truth, heat}, out);
  return out;
}

}  // namespace

std::vector<std::filesystem::path> write_gallery(const std::filesystem::path& dir,
                                                 const std::vector<SequenceSpec>& specs,
                                                 const Variant& variant,
                                                 const VariantSummary& summary, int sequences,
                                                 int frames) {
  std::vector<std::size_t> order;
  for (std::size_t s = 0; s < specs.size(); ++s)
    if (summary.per_sequence[s].success) order.push_back(s);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return summary.per_sequence[a].success->mean < summary.per_sequence[b].success->mean;
  });
  order.resize(std::min<std::size_t>(order.size(), sequences));
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const SequenceSpec& spec = specs[order[rank]];
    const Sequence sequence = spec.load();
    // What each frame gave, kept (masks and field copied) until the failures are known.
    std::vector<MethodFrame> given(sequence.frames.size());
    std::vector<DebugMaps> maps(sequence.frames.size());
    const std::vector<FrameOutcome> outcomes =
        run_variant(sequence, variant, 0, [&](int t, const MethodFrame& frame) {
          given[t] = frame;
          given[t].blob = frame.blob.clone();
          given[t].region = frame.region.clone();
          if (frame.maps) {
            maps[t].field = frame.maps->field.clone();
            given[t].maps = &maps[t];
          }
        });
    std::vector<int> failures;
    for (std::size_t t = 0; t < outcomes.size(); ++t)
      if (outcomes[t].counted && !outcomes[t].success) failures.push_back(static_cast<int>(t));
    const int shown = std::min<int>(frames, static_cast<int>(failures.size()));
    for (int k = 0; k < shown; ++k) {
      const int t = failures[k * failures.size() / shown];
      std::string still = spec.name;  // "protocol/still" in a report of several protocols
      std::replace(still.begin(), still.end(), '/', '_');
      char name[160];
      std::snprintf(name, sizeof name, "%02zu_%s_f%03d.png", rank + 1, still.c_str(), t);
      const std::filesystem::path file = dir / name;
      if (!cv::imwrite(file.string(), panels(sequence.frames[t], sequence.trails[t], given[t])))
        throw std::runtime_error("cannot write '" + file.string() + "'");
      written.push_back(file);
    }
  }
  return written;
}

}  // namespace trailswarm::eval
