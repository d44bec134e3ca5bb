// Reads a video file or a camera (given as its number), detects the trail in every frame and
// writes a video with the trail blob in red.      usage: trail_overlay <video | N> <out.mp4>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <trailswarm/trailswarm.hpp>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const std::string input = argv[1];
  cv::VideoCapture capture;
  const bool camera = input.find_first_not_of("0123456789") == std::string::npos;
  camera ? capture.open(std::stoi(input)) : capture.open(input);
  trailswarm::Detector detector(trailswarm::Config{});  // or Config::load("my.yaml")
  cv::VideoWriter writer;
  for (cv::Mat frame; capture.read(frame);) {
    const trailswarm::FrameResult& r = detector.process(frame);
    if (r.found) {
      frame.setTo(cv::Scalar(0, 0, 255), r.mask_input);
      cv::circle(frame, r.centroid_input, 6, cv::Scalar(255, 255, 255), cv::FILLED);
    }
    if (!writer.isOpened())
      writer.open(argv[2], cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 15, frame.size());
    writer.write(frame);
  }
  return writer.isOpened() ? 0 : 1;
}
