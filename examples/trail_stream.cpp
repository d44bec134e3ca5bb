// Detects the trail in a camera's or a video file's frames with the pipelined stream, which
// overlaps the two halves of the detector's work on consecutive frames, and prints one line per
// frame. A camera goes through a LatestFrameGrabber, so a detector slower than the camera works
// on the newest frame and drops the others; a file gives every frame.
//                                                      usage: trail_stream <video | N> [threads]
#include <cstdio>
#include <optional>
#include <string>

#include <opencv2/videoio.hpp>
#include <trailswarm/trailswarm.hpp>

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) return 2;
  const std::string input = argv[1];
  cv::VideoCapture capture;
  const bool camera = input.find_first_not_of("0123456789") == std::string::npos;
  camera ? capture.open(std::stoi(input)) : capture.open(input);
  if (!capture.isOpened()) return 1;
  const trailswarm::ThreadLimit threads(argc == 3 ? std::stoi(argv[2]) : 0);  // 0: all cores

  std::optional<trailswarm::LatestFrameGrabber> grabber;
  if (camera) grabber.emplace([&](cv::Mat& frame) { return capture.read(frame); });
  trailswarm::Detector detector(trailswarm::Config{});  // or Config::load("my.yaml")
  const int frames = trailswarm::run_stream(
      detector,
      [&](cv::Mat& frame) { return grabber ? grabber->next(frame) : capture.read(frame); },
      [](const trailswarm::FrameResult& r, const cv::Mat& frame) {  // in frame order
        if (!r.found) {
          std::printf("frame %d (%dx%d): no trail\n", r.frame_index, frame.cols, frame.rows);
          return;
        }
        std::printf("frame %d (%dx%d): trail at (%.0f, %.0f), heading %+.1f deg, %.0f%% sure\n",
                    r.frame_index, frame.cols, frame.rows, r.centroid_input.x, r.centroid_input.y,
                    r.heading_deg.value_or(r.orientation_deg), 100.0 * r.confidence);
      },
      {.max_in_flight = 3});
  std::printf("%d frames, %d dropped\n", frames, grabber ? grabber->dropped() : 0);
  return frames > 0 ? 0 : 1;
}
