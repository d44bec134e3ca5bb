#include "tools/frame_source.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace trailswarm {
namespace fs = std::filesystem;
namespace {

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  static const std::vector<std::string> kImages = {".png",  ".jpg",  ".jpeg", ".bmp", ".tif",
                                                   ".tiff", ".webp", ".ppm",  ".pgm"};
  return std::find(kImages.begin(), kImages.end(), ext) != kImages.end();
}

class FolderSource final : public FrameSource {
 public:
  explicit FolderSource(const fs::path& folder) : folder_(folder) {
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_regular_file() && is_image_file(entry.path())) files_.push_back(entry.path());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw SourceError("input folder '" + folder.string() + "' holds no images");
  }
  bool next(cv::Mat& bgr) override {
    if (index_ >= files_.size()) return false;
    const fs::path& file = files_[index_++];
    if (fs::file_size(file) == 0)
      throw SourceError("image '" + file.string() + "' is empty (0 bytes)");
    bgr = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (bgr.empty()) throw SourceError("image '" + file.string() + "' cannot be decoded");
    check_colour_frame(bgr, "image '" + file.string() + "'");
    return true;
  }
  std::string name() const override { return folder_.string(); }
  int frame_count() const override { return static_cast<int>(files_.size()); }

 private:
  fs::path folder_;
  std::vector<fs::path> files_;
  std::size_t index_ = 0;
};

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(cv::VideoCapture capture, std::string name, bool camera)
      : capture_(std::move(capture)), name_(std::move(name)), camera_(camera) {}
  bool next(cv::Mat& bgr) override {
    if (!capture_.read(bgr) || bgr.empty()) {
      report_early_end();
      return false;
    }
    check_colour_frame(bgr, name_ + " frame " + std::to_string(frames_));
    ++frames_;
    return true;
  }
  std::string name() const override { return name_; }
  double fps() const override { return capture_.get(cv::CAP_PROP_FPS); }
  int frame_count() const override {
    const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    return n > 0 ? static_cast<int>(n) : -1;
  }

 private:
  // A camera that stops, or a video that ends before the frame count in its header (truncated or
  // damaged): the run ends normally with the frames read so far, and says so once on stderr.
  void report_early_end() {
    if (reported_ || frames_ == 0) return;  // no frame at all: the run reports that as an error
    reported_ = true;
    const int announced = frame_count();
    if (camera_)
      std::cerr << "trailswarm: warning: " << name_ << " stopped delivering after " << frames_
                << " frames\n";
    else if (announced > frames_)
      std::cerr << "trailswarm: warning: input '" << name_ << "' ended after " << frames_
                << " of the " << announced << " frames in its header (truncated or damaged?)\n";
  }

  mutable cv::VideoCapture capture_;
  std::string name_;
  bool camera_;
  bool reported_ = false;
  int frames_ = 0;
};

}  // namespace

void check_colour_frame(const cv::Mat& frame, const std::string& where) {
  if (frame.empty()) throw SourceError(where + ": empty frame");
  if (frame.depth() != CV_8U)
    throw SourceError(where + ": " + std::to_string(8 * frame.elemSize1()) +
                      "-bit images are not supported; convert to 8-bit BGR");
  if (frame.channels() != 3)
    throw SourceError(where + ": " + std::to_string(frame.channels()) +
                      "-channel image; trailswarm needs 3-channel colour (BGR) frames");
}

std::unique_ptr<FrameSource> FrameSource::open(const std::string& input) {
  if (input.rfind("camera:", 0) == 0) {
    const std::string index = input.substr(7);
    if (index.empty() || index.size() > 4 || !std::all_of(index.begin(), index.end(), ::isdigit))
      throw SourceError("input '" + input + "': expected camera:N with N a camera index");
    cv::VideoCapture capture(std::stoi(index));
    if (!capture.isOpened()) throw SourceError("camera " + index + " cannot be opened");
    return std::make_unique<CaptureSource>(std::move(capture), input, true);
  }
  const fs::path path(input);
  std::error_code error;
  if (!fs::exists(path, error)) throw SourceError("input '" + input + "' does not exist");
  if (fs::is_directory(path, error)) return std::make_unique<FolderSource>(path);
  if (fs::file_size(path, error) == 0)
    throw SourceError("input '" + input + "' is empty (0 bytes)");
  cv::VideoCapture capture(input, cv::CAP_FFMPEG);
  if (!capture.isOpened())
    throw SourceError("input '" + input + "' cannot be opened as a video (or image folder)");
  return std::make_unique<CaptureSource>(std::move(capture), input, false);
}

}  // namespace trailswarm
