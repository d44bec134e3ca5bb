#include "tools/run_session.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <trailswarm/stream.hpp>

#include "tools/frame_rows.hpp"
#include "tools/interrupt.hpp"
#include "tools/overlay.hpp"
#include "tools/progress.hpp"
#include "tools/run_outputs.hpp"
#include "tools/snapshot.hpp"
#include "tools/video_writer.hpp"

namespace trailswarm {
namespace fs = std::filesystem;

OutputMasks masks_drawn(const RunOptions& options) {
  return options.write_video || !options.snapshot.empty() ? OutputMasks::kInput
                                                          : OutputMasks::kNone;
}

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame) {
  if (!options.snapshot.empty() && !cv::haveImageWriter(options.snapshot.string()))
    throw OutputError("snapshot '" + options.snapshot.string() +
                      "': not an image type OpenCV writes (use .png or .jpg)");
  RunOutputs outputs(options.force);
  const fs::path csv_file = outputs.add(options.out_dir / "frames.csv");
  const fs::path video_file =
      options.write_video ? outputs.add(options.out_dir / "overlay.mp4") : "";
  const fs::path jsonl_file = options.jsonl.empty() ? "" : outputs.add(options.jsonl);
  const fs::path snapshot_file = options.snapshot.empty() ? "" : outputs.add(options.snapshot);
  std::ofstream csv = open_text(csv_file), jsonl;
  csv << csv_header() << "\n";
  if (!jsonl_file.empty()) jsonl = open_text(jsonl_file);
  std::unique_ptr<VideoWriterThread> video;
  cv::Size video_size;
  cv::Mat overlay, mosaic, resized;
  const cv::Mat& view = options.mosaic ? mosaic : overlay;  // what the video and snapshot show

  RunSummary summary;
  const int total = options.max_frames >= 0 && source.frame_count() >= 0
                        ? std::min(options.max_frames, source.frame_count())
                    : options.max_frames >= 0 ? options.max_frames
                                              : source.frame_count();
  Progress progress(options.progress, total);
  const InterruptScope interrupt;
  int read = 0;
  const auto next = [&](cv::Mat& frame) {
    if (interrupt.requested() || (options.max_frames >= 0 && read >= options.max_frames) ||
        !source.next(frame))
      return false;
    ++read;
    return true;
  };
  const auto deliver = [&](const FrameResult& result, const cv::Mat& frame) {
    csv << csv_row(result) << "\n";
    if (jsonl.is_open()) jsonl << json_row(result) << "\n";
    if (options.write_video || !snapshot_file.empty()) {
      draw_overlay(frame, result, overlay);
      if (options.mosaic) draw_mosaic(overlay, detector.debug_maps(), mosaic);
    }
    if (options.write_video) {
      if (!video) {
        // the encoder takes neither 1-pixel sides nor huge frames: tiny or huge inputs are scaled
        video_size = cv::Size(std::clamp(view.cols, 16, 4096), std::clamp(view.rows, 16, 4096));
        const double fps = source.fps() > 0 && source.fps() < 1000 ? source.fps() : 10.0;
        video = std::make_unique<VideoWriterThread>(video_file, fps, video_size);
      }
      if (view.size() != video_size) {  // mixed, tiny or huge inputs: keep the first size
        cv::resize(view, resized, video_size);
        video->write(resized);
      } else {
        video->write(view);
      }
    }
    if (on_frame) on_frame(summary.frames, frame, result);
    ++summary.frames;
    progress.update(summary.frames);
  };
  const auto start = std::chrono::steady_clock::now();
  run_stream(detector, next, deliver);
  if (video) video->close();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish();
  summary.interrupted = interrupt.requested();
  if (summary.frames == 0 && !summary.interrupted)
    throw SourceError("input '" + source.name() + "' delivered no frames");
  close_text(csv, csv_file);
  if (jsonl.is_open()) close_text(jsonl, jsonl_file);
  if (!snapshot_file.empty() && !view.empty())
    write_snapshot(snapshot_file, view, options.snapshot_width);
  outputs.commit();
  return summary;
}

}  // namespace trailswarm
