// Where frames come from: a video file, a folder of images (name order), a camera, or the
// embedded demo sequence. Every failure is a SourceError whose message names the input.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace trailswarm {

class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Next frame as CV_8UC3 BGR; false at the end of the input. Throws SourceError for a frame
  // that cannot be read or is not 8-bit colour.
  virtual bool next(cv::Mat& bgr) = 0;
  virtual std::string name() const = 0;
  virtual double fps() const { return 0; }        // 0 if unknown
  virtual int frame_count() const { return -1; }  // -1 if unknown

  // "camera:N", a folder of images, or a video file.
  static std::unique_ptr<FrameSource> open(const std::string& input);
};

// Checks that a decoded frame is usable and explains why not ("where" names it).
void check_colour_frame(const cv::Mat& frame, const std::string& where);

}  // namespace trailswarm
