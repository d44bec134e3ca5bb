// The run loop of `trailswarm run` and `demo`: feed a frame source through a detector and write
// frames.csv (one row per frame, tools/frame_rows.hpp), overlay.mp4 and optionally a JSON-lines
// file and a snapshot image. Reading, detection (pipelined, pipeline/stream.cpp: the results are
// those of Detector::process() frame by frame) and encoding (on the video's own thread) of
// different frames overlap. Outputs are staged (tools/run_outputs.hpp), so a failed run never
// leaves a half-written result; SIGINT (Ctrl-C, tools/interrupt.hpp) ends the run after the
// frames in flight with every output complete; progress on stderr (tools/progress.hpp).
#pragma once

#include <filesystem>
#include <functional>

#include <opencv2/core.hpp>

#include "pipeline/detector.hpp"
#include "tools/frame_source.hpp"

namespace trailswarm {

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
  double seconds = 0;        // wall time from the first frame read to the last output written
  bool interrupted = false;  // SIGINT stopped the run early; the outputs hold the frames so far
};

// Called after each frame with the input frame and its result (e.g. to score it).
using FrameCallback = std::function<void(int index, const cv::Mat& frame, const FrameResult&)>;

// The masks a run draws, for its detector's output.masks: at input size for the overlay (the
// video or the snapshot), none for frames.csv and the JSON lines alone.
OutputMasks masks_drawn(const RunOptions& options);

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame = {});

}  // namespace trailswarm
