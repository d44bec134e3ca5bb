// `trailswarm run` and `demo`: feed a frame source through a detector and write frames.csv
// (one row per frame) and overlay.mp4. Outputs are written under temporary names and renamed
// when complete, so a failed run never leaves a half-written result.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "pipeline/detector.hpp"
#include "tools/frame_source.hpp"

namespace trailswarm {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path out_dir;
  int max_frames = -1;      // -1: the whole input
  bool write_video = true;  // overlay.mp4
  bool force = false;       // overwrite existing results in out_dir
  bool progress = true;     // progress lines on stderr
};

struct RunSummary {
  int frames = 0;
  double seconds = 0;  // wall time of process() calls only
};

// Called after each frame with the input frame and its result (e.g. to score it).
using FrameCallback = std::function<void(int index, const cv::Mat& frame, const FrameResult&)>;

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame = {});

// The header of frames.csv and one row; the ms_ columns are the only non-deterministic ones.
std::string csv_header();
std::string csv_row(const FrameResult& r);

}  // namespace trailswarm
