// `trailswarm run` and `demo`: feed a frame source through a detector and write frames.csv
// (one row per frame), overlay.mp4 and optionally a JSON-lines file and a snapshot image. Outputs
// are written under temporary names and renamed when complete, so a failed run never leaves a
// half-written result. SIGINT (Ctrl-C) ends the run after the current frame with every output
// complete; a second SIGINT kills it.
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
  int max_frames = -1;             // -1: the whole input
  bool write_video = true;         // overlay.mp4
  bool mosaic = false;             // the overlay shows C^I, C^C, P^I, P^C, F, S beside the frame
  std::filesystem::path jsonl;     // also one JSON object per frame here (empty: none)
  std::filesystem::path snapshot;  // the last frame's overlay as an image (empty: none)
  int snapshot_width = 0;          // > 0: the snapshot scaled to this width, 32 levels per channel
  bool force = false;              // overwrite existing results
  bool progress = true;            // on stderr: a bar on a terminal, plain lines otherwise
};

struct RunSummary {
  int frames = 0;
  double seconds = 0;        // wall time of process() calls only
  bool interrupted = false;  // SIGINT stopped the run early; the outputs hold the frames so far
};

// Called after each frame with the input frame and its result (e.g. to score it).
using FrameCallback = std::function<void(int index, const cv::Mat& frame, const FrameResult&)>;

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame = {});

// The header of frames.csv and one row; the ms_ columns are the only non-deterministic ones.
std::string csv_header();
std::string csv_row(const FrameResult& r);
// A frames.csv line (header or row) without its timing columns (ms_total and after), which are
// the only ones that differ between runs.
std::string without_timing(const std::string& csv_line);
// One line of the JSON-lines output: the CSV's values (booleans as true/false), the homography
// (row-major) and the stage times under "ms".
std::string json_row(const FrameResult& r);

}  // namespace trailswarm
