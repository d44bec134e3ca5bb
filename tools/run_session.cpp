#include "tools/run_session.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tools/overlay.hpp"

namespace trailswarm {
namespace fs = std::filesystem;
namespace {

// Removes the temporary files unless the run completed.
struct PartialFiles {
  std::vector<fs::path> paths;
  bool committed = false;
  ~PartialFiles() {
    if (committed) return;
    std::error_code ignored;
    for (const auto& p : paths) fs::remove(p, ignored);
  }
};

void prepare_output(const RunOptions& options) {
  std::error_code error;
  fs::create_directories(options.out_dir, error);
  if (error || !fs::is_directory(options.out_dir))
    throw OutputError("output folder '" + options.out_dir.string() + "' cannot be created");
  if (options.force) return;
  for (const char* name : {"frames.csv", "overlay.mp4"})
    if (fs::exists(options.out_dir / name))
      throw OutputError("output folder '" + options.out_dir.string() + "' already holds " + name +
                        "; pass --force to overwrite it");
}

}  // namespace

std::string csv_header() {
  return "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,ms_total,"
         "ms_conspicuity,ms_appearance,ms_motion,ms_swarm,ms_field,ms_output,ms_learning";
}

std::string csv_row(const FrameResult& r) {
  char line[512];
  const StageTimes& t = r.times;
  std::snprintf(line, sizeof line,
                "%d,%d,%.3f,%.3f,%.3f,%.1f,%.6f,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f",
                r.frame_index, r.found ? 1 : 0, r.centroid_input.x, r.centroid_input.y,
                r.orientation_deg, r.area_input_px, r.max_activation, r.motion_ok ? 1 : 0,
                r.learned ? 1 : 0, t.total, t.conspicuity, t.appearance, t.motion, t.swarm, t.field,
                t.output, t.learning);
  return line;
}

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame) {
  prepare_output(options);
  const fs::path csv_path = options.out_dir / "frames.csv";
  const fs::path video_path = options.out_dir / "overlay.mp4";
  PartialFiles partial{
      {options.out_dir / "frames.partial.csv", options.out_dir / "overlay.partial.mp4"}};

  std::ofstream csv(partial.paths[0]);
  if (!csv) throw OutputError("cannot write '" + partial.paths[0].string() + "'");
  csv << csv_header() << "\n";
  cv::VideoWriter video;
  cv::Size video_size;
  cv::Mat frame, overlay, resized;

  RunSummary summary;
  const int total = options.max_frames >= 0 && source.frame_count() >= 0
                        ? std::min(options.max_frames, source.frame_count())
                    : options.max_frames >= 0 ? options.max_frames
                                              : source.frame_count();
  while ((options.max_frames < 0 || summary.frames < options.max_frames) && source.next(frame)) {
    const auto start = std::chrono::steady_clock::now();
    const FrameResult& result = detector.process(frame);
    summary.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    csv << csv_row(result) << "\n";
    if (options.write_video) {
      draw_overlay(frame, result, overlay);
      if (!video.isOpened()) {
        // the encoder takes neither 1-pixel sides nor huge frames: tiny or huge inputs are scaled
        video_size =
            cv::Size(std::clamp(overlay.cols, 16, 4096), std::clamp(overlay.rows, 16, 4096));
        const double fps = source.fps() > 0 && source.fps() < 1000 ? source.fps() : 10.0;
        video.open(partial.paths[1].string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                   video_size);
        if (!video.isOpened())
          throw OutputError("cannot write video '" + partial.paths[1].string() + "'");
      }
      if (overlay.size() != video_size) {  // mixed, tiny or huge inputs: keep the first size
        cv::resize(overlay, resized, video_size);
        video.write(resized);
      } else {
        video.write(overlay);
      }
    }
    if (on_frame) on_frame(summary.frames, frame, result);
    ++summary.frames;
    if (options.progress && (summary.frames % 25 == 0)) {
      std::cerr << "trailswarm: frame " << summary.frames;
      if (total > 0) std::cerr << "/" << total;
      std::cerr << " (" << static_cast<int>(summary.frames / std::max(1e-9, summary.seconds))
                << " frames/s)\n";
    }
  }
  if (summary.frames == 0) throw SourceError("input '" + source.name() + "' delivered no frames");
  csv.close();
  if (!csv) throw OutputError("writing '" + partial.paths[0].string() + "' failed");
  video.release();
  fs::rename(partial.paths[0], csv_path);
  if (options.write_video) fs::rename(partial.paths[1], video_path);
  partial.committed = true;
  return summary;
}

}  // namespace trailswarm
