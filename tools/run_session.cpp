#include "tools/run_session.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tools/overlay.hpp"

namespace trailswarm {
namespace fs = std::filesystem;
namespace {

// Each output is written under <stem>.partial<ext> beside its final name and renamed once
// complete; the destructor removes the partial files of a run that did not complete.
class Outputs {
 public:
  explicit Outputs(bool force) : force_(force) {}
  ~Outputs() {
    if (committed_) return;
    std::error_code ignored;
    for (const auto& [partial, final] : files_) fs::remove(partial, ignored);
  }
  // Refuses (unless force) to replace an existing result; creates the folder. Returns the
  // partial name to write.
  fs::path add(const fs::path& path) {
    std::error_code error;
    const fs::path folder = path.parent_path().empty() ? "." : path.parent_path();
    fs::create_directories(folder, error);
    if (error || !fs::is_directory(folder))
      throw OutputError("output folder '" + folder.string() + "' cannot be created");
    if (!force_ && fs::exists(path))
      throw OutputError("'" + path.string() + "' already exists; pass --force to overwrite it");
    files_.emplace_back(folder / (path.stem().string() + ".partial" + path.extension().string()),
                        path);
    return files_.back().first;
  }
  // Renames every partial file that was written (no video without a frame) to its final name.
  void commit() {
    for (const auto& [partial, final] : files_)
      if (fs::exists(partial)) fs::rename(partial, final);
    committed_ = true;
  }

 private:
  bool force_;
  std::vector<std::pair<fs::path, fs::path>> files_;  // (partial, final)
  bool committed_ = false;
};

std::ofstream open_text(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw OutputError("cannot write '" + path.string() + "'");
  return out;
}

void close_text(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out) throw OutputError("writing '" + path.string() + "' failed");
}

volatile std::sig_atomic_t interrupt_requested = 0;
extern "C" void on_interrupt(int) {
  interrupt_requested = 1;
}

// While alive, the first SIGINT asks the run to stop after the current frame; SA_RESETHAND
// restores the default action, so a second one terminates at once.
class InterruptScope {
 public:
  InterruptScope() {
    interrupt_requested = 0;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptScope() { sigaction(SIGINT, &previous_, nullptr); }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  bool requested() const { return interrupt_requested != 0; }

 private:
  struct sigaction previous_ {};
};

std::string duration_text(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

// Progress on stderr, by wall time: on a terminal a bar redrawn in place at most 10 times a
// second, otherwise a plain line every 25 frames.
class Progress {
 public:
  Progress(bool enabled, int total)
      : enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1), total_(total) {}
  void update(int frames) {
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (tty_ && (elapsed - last_draw_ >= 0.1 || frames == total_)) {
      last_draw_ = elapsed;
      std::cerr << "\r" << text(frames, elapsed) << "\x1b[K" << std::flush;
      drawn_ = true;
    } else if (!tty_ && frames % 25 == 0) {
      std::cerr << "trailswarm: " << text(frames, elapsed) << "\n";
    }
  }
  // Ends the bar's line, so what follows starts on a fresh one.
  void finish() {
    if (drawn_) std::cerr << "\n";
  }

 private:
  std::string text(int frames, double elapsed) const {
    const double fps = frames / std::max(elapsed, 1e-9);
    char buffer[160];
    if (total_ <= 0) {
      std::snprintf(buffer, sizeof buffer, "frame %d, %.1f frames/s", frames, fps);
      return buffer;
    }
    const double done = std::min(1.0, static_cast<double>(frames) / total_);
    std::string bar;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(done * kWidth);
      bar = "[" + std::string(kWidth, '.') + "] ";
      std::fill_n(bar.begin() + 1, filled, '#');
    }
    std::snprintf(buffer, sizeof buffer, "frame %d/%d (%.0f%%), %.1f frames/s, ETA %s", frames,
                  total_, 100 * done, fps,
                  duration_text(std::max(0, total_ - frames) / std::max(fps, 1e-9)).c_str());
    return bar + buffer;
  }

  bool enabled_, tty_;
  int total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_draw_ = -1;
  bool drawn_ = false;
};

// Scaled to width (when > 0) with colours reduced to 32 levels per channel, which keeps a PNG
// for documentation small.
void write_snapshot(const fs::path& file, const cv::Mat& view, int width) {
  cv::Mat image = view;
  if (width > 0) {
    cv::resize(view, image, cv::Size(width, std::max(1, view.rows * width / view.cols)), 0, 0,
               cv::INTER_AREA);
    image.convertTo(image, CV_8U, 1.0 / 8);
    image.convertTo(image, CV_8U, 8);
  }
  if (!cv::imwrite(file.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw OutputError("cannot write image '" + file.string() + "'");
}

// heading_deg with 3 decimals, or `none` without a heading.
std::string heading_text(const FrameResult& r, const char* none) {
  if (!r.heading_deg) return none;
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *r.heading_deg);
  return text;
}

}  // namespace

std::string csv_header() {
  return "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
         "heading_deg,confidence,ms_total,"
         "ms_conspicuity,ms_appearance,ms_motion,ms_swarm,ms_field,ms_output,ms_learning";
}

std::string csv_row(const FrameResult& r) {
  char line[512];
  const StageTimes& t = r.times;
  std::snprintf(line, sizeof line,
                "%d,%d,%.3f,%.3f,%.3f,%.1f,%.6f,%d,%d,%.1f,%s,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                "%.3f,%.3f",
                r.frame_index, r.found ? 1 : 0, r.centroid_input.x, r.centroid_input.y,
                r.orientation_deg, r.area_input_px, r.max_activation, r.motion_ok ? 1 : 0,
                r.learned ? 1 : 0, r.region_area_input_px, heading_text(r, "").c_str(),
                r.confidence, t.total, t.conspicuity, t.appearance, t.motion, t.swarm, t.field,
                t.output, t.learning);
  return line;
}

std::string without_timing(const std::string& csv_line) {
  static const std::string header = csv_header();
  static const auto kTimingColumn =
      std::count(header.begin(), header.begin() + header.find(",ms_total"), ',') + 1;
  std::size_t at = 0;
  for (int comma = 0; comma < kTimingColumn; ++comma) {
    at = csv_line.find(',', at);
    if (at == std::string::npos) return csv_line;
    ++at;
  }
  return csv_line.substr(0, at);
}

std::string json_row(const FrameResult& r) {
  auto boolean = [](bool b) { return b ? "true" : "false"; };
  const cv::Matx33d& h = r.homography;
  const StageTimes& t = r.times;
  char line[1024];
  std::snprintf(line, sizeof line,
                "{\"frame\":%d,\"found\":%s,\"cx\":%.3f,\"cy\":%.3f,\"orientation_deg\":%.3f,"
                "\"area_px\":%.1f,\"max_activation\":%.6f,\"motion_ok\":%s,\"learned\":%s,"
                "\"region_px\":%.1f,\"heading_deg\":%s,\"confidence\":%.4f,\"homography\":[%.9g,%."
                "9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g],"
                "\"ms\":{\"total\":%.3f,\"conspicuity\":%.3f,\"appearance\":%.3f,\"motion\":%.3f,"
                "\"swarm\":%.3f,\"field\":%.3f,\"output\":%.3f,\"learning\":%.3f}}",
                r.frame_index, boolean(r.found), r.centroid_input.x, r.centroid_input.y,
                r.orientation_deg, r.area_input_px, r.max_activation, boolean(r.motion_ok),
                boolean(r.learned), r.region_area_input_px, heading_text(r, "null").c_str(),
                r.confidence, h(0, 0), h(0, 1), h(0, 2), h(1, 0), h(1, 1), h(1, 2), h(2, 0),
                h(2, 1), h(2, 2), t.total, t.conspicuity, t.appearance, t.motion, t.swarm, t.field,
                t.output, t.learning);
  return line;
}

RunSummary run_session(Detector& detector, FrameSource& source, const RunOptions& options,
                       const FrameCallback& on_frame) {
  if (!options.snapshot.empty() && !cv::haveImageWriter(options.snapshot.string()))
    throw OutputError("snapshot '" + options.snapshot.string() +
                      "': not an image type OpenCV writes (use .png or .jpg)");
  Outputs outputs(options.force);
  const fs::path csv_file = outputs.add(options.out_dir / "frames.csv");
  const fs::path video_file =
      options.write_video ? outputs.add(options.out_dir / "overlay.mp4") : "";
  const fs::path jsonl_file = options.jsonl.empty() ? "" : outputs.add(options.jsonl);
  const fs::path snapshot_file = options.snapshot.empty() ? "" : outputs.add(options.snapshot);
  std::ofstream csv = open_text(csv_file), jsonl;
  csv << csv_header() << "\n";
  if (!jsonl_file.empty()) jsonl = open_text(jsonl_file);
  cv::VideoWriter video;
  cv::Size video_size;
  cv::Mat frame, overlay, mosaic, resized;
  const cv::Mat& view = options.mosaic ? mosaic : overlay;  // what the video and snapshot show

  RunSummary summary;
  const int total = options.max_frames >= 0 && source.frame_count() >= 0
                        ? std::min(options.max_frames, source.frame_count())
                    : options.max_frames >= 0 ? options.max_frames
                                              : source.frame_count();
  Progress progress(options.progress, total);
  const InterruptScope interrupt;
  while (!interrupt.requested() &&
         (options.max_frames < 0 || summary.frames < options.max_frames) && source.next(frame)) {
    const auto start = std::chrono::steady_clock::now();
    const FrameResult& result = detector.process(frame);
    summary.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    csv << csv_row(result) << "\n";
    if (jsonl.is_open()) jsonl << json_row(result) << "\n";
    if (options.write_video || !snapshot_file.empty()) {
      draw_overlay(frame, result, overlay);
      if (options.mosaic) draw_mosaic(overlay, detector.debug_maps(), mosaic);
    }
    if (options.write_video) {
      if (!video.isOpened()) {
        // the encoder takes neither 1-pixel sides nor huge frames: tiny or huge inputs are scaled
        video_size = cv::Size(std::clamp(view.cols, 16, 4096), std::clamp(view.rows, 16, 4096));
        const double fps = source.fps() > 0 && source.fps() < 1000 ? source.fps() : 10.0;
        video.open(video_file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                   video_size);
        if (!video.isOpened())
          throw OutputError("cannot write video '" + video_file.string() + "'");
      }
      if (view.size() != video_size) {  // mixed, tiny or huge inputs: keep the first size
        cv::resize(view, resized, video_size);
        video.write(resized);
      } else {
        video.write(view);
      }
    }
    if (on_frame) on_frame(summary.frames, frame, result);
    ++summary.frames;
    progress.update(summary.frames);
  }
  progress.finish();
  summary.interrupted = interrupt.requested();
  if (summary.frames == 0 && !summary.interrupted)
    throw SourceError("input '" + source.name() + "' delivered no frames");
  close_text(csv, csv_file);
  if (jsonl.is_open()) close_text(jsonl, jsonl_file);
  video.release();
  if (!snapshot_file.empty() && !view.empty())
    write_snapshot(snapshot_file, view, options.snapshot_width);
  outputs.commit();
  return summary;
}

}  // namespace trailswarm
