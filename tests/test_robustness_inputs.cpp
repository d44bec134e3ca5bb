// Bad and unusual inputs, through the API (FrameSource, Detector, run_session) and the CLI: every
// case ends with a clear error or a complete result, and never leaves a half-written output.
// The plainer CLI cases (missing path, empty folder, zero-byte file, text named .mp4, grey and
// 16-bit images, bad options) are in test_cli.cpp (CliTest.BadInputsFailWithClearMessages).
#include <chrono>
#include <csignal>
#include <thread>

#include <unistd.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "pipeline/detector.hpp"
#include "tests/test_robustness.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/frame_source.hpp"
#include "tools/run_session.hpp"

namespace trailswarm {
namespace {

using namespace robustness;

const demo::DemoSequence& small_demo() {
  static const demo::DemoSequence sequence{demo::DemoOptions{30, {160, 120}, 7}};
  return sequence;
}

// Writes the small demo as a video (fourcc) and cuts the file to `keep` of its size.
void write_video(const std::string& file, int fourcc, double keep = 1.0) {
  {
    cv::VideoWriter writer(file, fourcc, 10, small_demo().options().size);
    ASSERT_TRUE(writer.isOpened()) << file;
    for (int i = 0; i < small_demo().size(); ++i) writer.write(small_demo().frame(i).bgr);
  }
  fs::resize_file(file, static_cast<std::uintmax_t>(fs::file_size(file) * keep));
}

const int kMp4 = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
const int kMjpg = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');

std::string source_error(const std::string& input) {
  try {
    auto source = FrameSource::open(input);
    for (cv::Mat frame; source->next(frame);) {
    }
  } catch (const SourceError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SourceError for " << input;
  return "";
}

// A frame source that delivers `frames` demo frames and then stops (a camera unplugged) or
// throws (a read error).
class StoppingSource final : public FrameSource {
 public:
  StoppingSource(int frames, bool throws) : frames_(frames), throws_(throws) {}
  bool next(cv::Mat& bgr) override {
    if (index_ == frames_) {
      if (throws_) throw SourceError("test source: read error");
      return false;
    }
    bgr = small_demo().frame(index_++).bgr;
    return true;
  }
  std::string name() const override { return "stopping source"; }

 private:
  int frames_, index_ = 0;
  bool throws_;
};

// ---- the API ---------------------------------------------------------------------------------

class RobustnessApi : public ScratchTest {};

TEST_F(RobustnessApi, UnopenableInputsThrowSourceErrorsNamingThem) {
  fs::create_directories(path("no_images"));
  write_text(path("no_images/notes.txt"), "x");
  std::ofstream(path("zero.mp4")).close();
  write_text(path("text.mp4"), "this is text, not a video");
  write_video(path("cut.mp4"), kMp4, 0.5);  // an mp4 keeps its index at the end: cut, no index
  const struct {
    std::string input, message;
  } cases[] = {{path("missing"), "does not exist"},
               {path("no_images"), "holds no images"},
               {path("zero.mp4"), "empty (0 bytes)"},
               {path("text.mp4"), "cannot be opened as a video"},
               {path("cut.mp4"), "cannot be opened as a video"},
               {"camera:99999999999", "camera:N"}};
  for (const auto& c : cases) {
    const std::string e = source_error(c.input);
    EXPECT_CONTAINS(e, c.message);
    EXPECT_CONTAINS(e, c.input);
  }
}

TEST_F(RobustnessApi, FolderFramesThatAreNotBgrAreRejected) {
  const struct {
    cv::Mat image;
    std::string message;
  } cases[] = {{cv::Mat(20, 30, CV_8UC1, cv::Scalar(9)), "1-channel"},
               {cv::Mat(20, 30, CV_16UC3, cv::Scalar(900, 9, 9)), "16-bit"},
               {cv::Mat(20, 30, CV_8UC4, cv::Scalar(9, 9, 9, 255)), "4-channel"}};
  for (const auto& c : cases) {
    fs::remove_all(path("f"));
    fs::create_directories(path("f"));
    cv::imwrite(path("f/a.png"), c.image);
    const std::string e = source_error(path("f"));
    EXPECT_CONTAINS(e, c.message);
    EXPECT_CONTAINS(e, "a.png");
  }
  std::ofstream(path("f/b.png")).close();  // a zero-byte image after a good one
  cv::imwrite(path("f/a.png"), small_demo().frame(0).bgr);
  EXPECT_CONTAINS(source_error(path("f")), "b.png' is empty (0 bytes)");
}

TEST_F(RobustnessApi, TruncatedVideoEndsEarlyWithAWarning) {
  write_video(path("cut.avi"), kMjpg, 0.5);  // AVI decodes without its index: a short video
  auto source = FrameSource::open(path("cut.avi"));
  EXPECT_EQ(source->frame_count(), small_demo().size());
  testing::internal::CaptureStderr();
  int frames = 0;
  for (cv::Mat frame; source->next(frame); ++frames) ASSERT_EQ(frame.type(), CV_8UC3);
  cv::Mat frame;
  EXPECT_FALSE(source->next(frame));  // stays ended, warns once
  const std::string warning = testing::internal::GetCapturedStderr();
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, small_demo().size());
  EXPECT_CONTAINS(warning, "ended after " + std::to_string(frames) + " of the 30 frames");
  EXPECT_EQ(warning.find("ended after", warning.find("ended after") + 1), std::string::npos);
}

TEST_F(RobustnessApi, MixedFrameSizesAreEachProcessedAtTheirOwnSize) {
  const std::vector<cv::Size> sizes = {{160, 120}, {1280, 720}, {1, 1}, {37, 91}, {640, 480}};
  fs::create_directories(path("mixed"));
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    cv::Mat frame;
    cv::resize(small_demo().frame(static_cast<int>(i)).bgr, frame, sizes[i]);
    cv::imwrite(path("mixed/f" + std::to_string(i) + ".png"), frame);
  }
  auto source = FrameSource::open(path("mixed"));
  Detector detector{Config{}};
  std::size_t i = 0;
  for (cv::Mat frame; source->next(frame); ++i) {
    ASSERT_LT(i, sizes.size());
    EXPECT_EQ(frame.size(), sizes[i]);
    const FrameResult& r = detector.process(frame);
    EXPECT_EQ(r.mask_input.size(), sizes[i]);
    EXPECT_TRUE(std::isfinite(r.max_activation));
  }
  EXPECT_EQ(i, sizes.size());
}

TEST_F(RobustnessApi, FramesAboveThePixelLimitAreRejectedNotResized) {
  Config config;
  config.frame.max_input_pixels = 100 * 100;
  Detector detector(config);
  EXPECT_NO_THROW(detector.process(cv::Mat(100, 100, CV_8UC3, cv::Scalar(1, 2, 3))));
  try {
    detector.process(cv::Mat(100, 101, CV_8UC3, cv::Scalar(1, 2, 3)));
    ADD_FAILURE() << "a 101x100 frame passed a 10000-pixel limit";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "frame.max_input_pixels");
    EXPECT_CONTAINS(e.what(), "101x100");
  }
  cv::Mat frame;
  cv::resize(small_demo().frame(0).bgr, frame, {100, 100});
  EXPECT_NO_THROW(detector.process(frame));  // still usable

  // The default limit, 50 megapixels (the frame is rejected before any pixel is read).
  Detector defaults{Config{}};
  EXPECT_EQ(Config{}.frame.max_input_pixels, 50'000'000);
  EXPECT_THROW(defaults.process(cv::Mat(1, 50'000'001, CV_8UC3)), InputError);
}

TEST_F(RobustnessApi, SourceThatStopsEarlyLeavesCompleteOutputs) {
  Detector detector{Config{}};
  StoppingSource source(7, false);
  RunOptions options;
  options.out_dir = path("out");
  options.progress = false;
  const RunSummary summary = run_session(detector, source, options);
  EXPECT_EQ(summary.frames, 7);
  EXPECT_EQ(lines(path("out/frames.csv")).size(), 8u);
  cv::VideoCapture video(path("out/overlay.mp4"));
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), 7);
  EXPECT_EQ(files_in(path("out")), (std::vector<std::string>{"frames.csv", "overlay.mp4"}));
}

// run_session reads, detects and encodes different frames at once (the flow graph and the video's
// thread): its results are still those of process() frame by frame, in order, and the video holds
// every overlay.
TEST_F(RobustnessApi, OverlappedRunGivesTheResultsOfProcessInOrder) {
  constexpr int kFrames = 20;
  Config config;
  config.output.masks = OutputMasks::kInput;
  Detector overlapped(config), reference(config);
  StoppingSource source(kFrames, false);
  RunOptions options;
  options.out_dir = path("out");
  options.progress = false;
  int checked = 0;
  run_session(overlapped, source, options, [&](int index, const cv::Mat&, const FrameResult& r) {
    EXPECT_EQ(index, checked);
    const FrameResult& expected = reference.process(small_demo().frame(index).bgr);
    EXPECT_EQ(r.found, expected.found) << "frame " << index;
    EXPECT_EQ(r.centroid_input, expected.centroid_input) << "frame " << index;
    EXPECT_EQ(r.heading_deg, expected.heading_deg) << "frame " << index;
    EXPECT_EQ(r.trail.probability, expected.trail.probability) << "frame " << index;
    EXPECT_EQ(r.trail.left, expected.trail.left) << "frame " << index;
    EXPECT_EQ(r.confidence, expected.confidence) << "frame " << index;
    EXPECT_EQ(cv::countNonZero(r.mask_input != expected.mask_input), 0) << "frame " << index;
    ++checked;
  });
  EXPECT_EQ(checked, kFrames);
  cv::VideoCapture video(path("out/overlay.mp4"));
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), kFrames);
}

TEST_F(RobustnessApi, SourceErrorMidRunLeavesNoOutputFile) {
  Detector detector{Config{}};
  StoppingSource source(7, true);
  RunOptions options;
  options.out_dir = path("out");
  options.progress = false;
  EXPECT_THROW(run_session(detector, source, options), SourceError);
  EXPECT_EQ(files_in(path("out")), std::vector<std::string>{});
}

// ---- the CLI ---------------------------------------------------------------------------------

class RobustnessCli : public ScratchTest {
 protected:
  // A folder of `n` small demo frames.
  std::string frames_folder(const std::string& name, int n) {
    fs::create_directories(path(name));
    for (int i = 0; i < n; ++i)
      cv::imwrite(path(name + "/f" + std::to_string(10 + i) + ".png"), small_demo().frame(i).bgr);
    return path(name);
  }
  // Runs the CLI expecting failure: non-zero exit, the message, and no file in the output folder.
  void expect_failure(const std::string& args, const std::string& message,
                      const std::string& out = "o") {
    const CliResult r = cli(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_CONTAINS(r.output, message);
    EXPECT_CONTAINS(r.output, "trailswarm: error:");
    EXPECT_EQ(files_in(path(out)), std::vector<std::string>{}) << args;
  }
};

TEST_F(RobustnessCli, RgbaImagesAreRejected) {
  fs::create_directories(path("rgba"));
  cv::imwrite(path("rgba/a.png"), cv::Mat(48, 64, CV_8UC4, cv::Scalar(9, 99, 9, 255)));
  expect_failure("run --input " + path("rgba") + " --out " + path("o"), "4-channel");
}

TEST_F(RobustnessCli, TruncatedMp4IsRejected) {
  write_video(path("cut.mp4"), kMp4, 0.6);
  expect_failure("run --input " + path("cut.mp4") + " --out " + path("o"),
                 "cannot be opened as a video");
}

TEST_F(RobustnessCli, BadFrameMidFolderRemovesThePartialOutputs) {
  frames_folder("frames", 4);
  cv::imwrite(path("frames/f99.png"), cv::Mat(48, 64, CV_8UC1, cv::Scalar(9)));  // the last one
  expect_failure("run --input " + path("frames") + " --out " + path("o"), "f99.png");
}

TEST_F(RobustnessCli, FrameAboveTheConfiguredPixelLimitIsRejected) {
  frames_folder("frames", 2);  // 160x120 = 19200 pixels
  write_text(path("limit.yaml"), "frame:\n  max_input_pixels: 19199\n");
  expect_failure(
      "run --input " + path("frames") + " --out " + path("o") + " --config " + path("limit.yaml"),
      "frame.max_input_pixels");
}

TEST_F(RobustnessCli, OutputPathThatIsAFileIsRejected) {
  frames_folder("frames", 1);
  write_text(path("taken"), "a file, not a folder");
  const CliResult r = cli("run --input " + path("frames") + " --out " + path("taken"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_CONTAINS(r.output, "cannot be created");
  EXPECT_EQ(lines(path("taken")), std::vector<std::string>{"a file, not a folder"});
}

TEST_F(RobustnessCli, TruncatedVideoEndsWithAWarningAndCompleteOutputs) {
  write_video(path("cut.avi"), kMjpg, 0.5);
  int readable = 0;
  {
    cv::VideoCapture capture(path("cut.avi"), cv::CAP_FFMPEG);
    for (cv::Mat f; capture.read(f);) ++readable;
  }
  ASSERT_GT(readable, 0);
  ASSERT_LT(readable, small_demo().size());
  const CliResult r = cli("run --input " + path("cut.avi") + " --out " + path("o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_CONTAINS(r.output, "ended after " + std::to_string(readable) + " of the 30 frames");
  EXPECT_EQ(lines(path("o/frames.csv")).size(), readable + 1u);
  cv::VideoCapture video(path("o/overlay.mp4"));
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), readable);
  EXPECT_EQ(files_in(path("o")), (std::vector<std::string>{"frames.csv", "overlay.mp4"}));
}

TEST_F(RobustnessCli, MixedSizesAndOnePixelFramesRunToTheEnd) {
  const std::vector<cv::Size> sizes = {{160, 120}, {1, 1}, {1280, 720}, {37, 91}, {3, 1}};
  fs::create_directories(path("mixed"));
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    cv::Mat frame;
    cv::resize(small_demo().frame(static_cast<int>(i)).bgr, frame, sizes[i]);
    cv::imwrite(path("mixed/f" + std::to_string(i) + ".png"), frame);
  }
  fs::create_directories(path("tiny"));
  cv::imwrite(path("tiny/a.png"), cv::Mat(1, 1, CV_8UC3, cv::Scalar(40, 120, 60)));
  for (const std::string input : {"mixed", "tiny"}) {
    const CliResult r = cli("run --input " + path(input) + " --out " + path("o_" + input));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = lines(path("o_" + input + "/frames.csv"));
    EXPECT_EQ(rows.size(), (input == "mixed" ? sizes.size() : 1u) + 1);
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].find("nan"), std::string::npos);
    cv::VideoCapture video(path("o_" + input + "/overlay.mp4"));
    EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), rows.size() - 1.0);
  }
}

// ---- configuration through the CLI ------------------------------------------------------------
// test_config.cpp checks Config::parse/load case by case; here each kind of bad file goes through
// `trailswarm run`: exit code 1, a message naming the file and the key, no output folder.

TEST_F(RobustnessCli, BadConfigFilesNameTheFileAndTheKey) {
  const std::string frames = frames_folder("frames", 1);
  const struct {
    std::string file, text, key;
  } cases[] = {
      {"malformed.yaml", "swarm:\n  rounds: [1, 2\n", "malformed yaml"},
      {"malformed.json", R"({"swarm": {"rounds": 3})", "malformed json"},
      {"length_error.yaml", " b:i\n :", "malformed yaml"},  // found by fuzz_config
      {"unknown.json", R"({"swarm": {"roundz": 3}})", "swarm.roundz"},
      {"unknown_section.yaml", "swarms:\n  rounds: 3\n", "swarms"},
      {"type.yaml", "swarm:\n  iterations: many\n", "swarm.iterations"},
      {"type.json", R"({"frame": {"map_width": "wide"}})", "frame.map_width"},
      {"list.yaml", "conspicuity:\n  centre_levels: [2, x]\n", "conspicuity.centre_levels"},
      {"nan.yaml", "field:\n  input_gain: .nan\n", "field.input_gain"},
      {"inf.yaml", "field:\n  dt_over_tau: .inf\n", "field.dt_over_tau"},
      {"inf.json", R"({"swarm": {"lambda": 1e999}})", "swarm.lambda"},
      {"zero_n.yaml", "swarm:\n  rounds: 0\n", "swarm.rounds"},
      {"zero_eta.yaml", "swarm:\n  iterations: 0\n", "swarm.iterations"},
      {"negative_eta.json", R"({"swarm": {"iterations": -5}})", "swarm.iterations"},
      {"zero_map.yaml", "frame:\n  map_width: 0\n", "frame.map_width"},
      {"negative_map.json", R"({"frame": {"map_height": -120}})", "frame.map_height"},
      {"huge_count.yaml", "swarm:\n  rounds: 99999999999\n", "swarm.rounds"},
      {"map_too_big.yaml", "frame:\n  processing_width: 100\n  processing_height: 80\n",
       "frame.map_width"},
      {"zero_limit.yaml", "frame:\n  max_input_pixels: 0\n", "frame.max_input_pixels"},
      {"config.txt", "seed: 3\n", ".yaml"},
  };
  for (const auto& c : cases) {
    write_text(path(c.file), c.text);
    const CliResult r =
        cli("run --input " + frames + " --out " + path("o") + " --config " + path(c.file));
    EXPECT_EQ(r.exit_code, 1) << c.file << "\n" << r.output;
    EXPECT_CONTAINS(r.output, c.key);
    EXPECT_CONTAINS(r.output, path(c.file));
    EXPECT_FALSE(fs::exists(path("o"))) << c.file;
  }
}

// The YAML parser throws std::length_error for this text (found by fuzz_config): it must reach
// the caller as a ConfigError, like every other parse failure.
TEST(RobustnessConfig, ParserExceptionsBecomeConfigErrors) {
  EXPECT_THROW(Config::parse(" b:i\n :"), ConfigError);
}

// ---- outputs ---------------------------------------------------------------------------------

// Starts the CLI in the background (output discarded); returns its process id.
pid_t spawn_cli(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(TRAILSWARM_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execv(TRAILSWARM_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

// Runs a long demo into `out` and kills it with SIGKILL once rows are being written.
void kill_mid_run(const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"demo", "--frames", "5000", "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = spawn_cli(args);
  ASSERT_GT(pid, 0);
  // wait for a partial frames file with rows in it (named frames.partial.csv today)
  bool writing = false;
  for (int waited = 0; waited < 1200 && !writing; ++waited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& name : files_in(out))
      writing |= name.rfind("frames.", 0) == 0 && name != "frames.csv" && fs::file_size(out / name);
  }
  kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(writing) << "the run never started writing";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run ended by itself";
}

TEST_F(RobustnessCli, ExistingJsonlIsNotOverwrittenWithoutForce) {
  write_text(path("f.jsonl"), "precious");
  const std::string args =
      "demo --frames 2 --no-video --out " + path("o") + " --jsonl " + path("f.jsonl");
  const CliResult refused = cli(args);
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_CONTAINS(refused.output, "--force");
  EXPECT_EQ(lines(path("f.jsonl")), std::vector<std::string>{"precious"});
  EXPECT_FALSE(fs::exists(path("o/frames.csv")));
  ASSERT_EQ(cli(args + " --force").exit_code, 0);
  EXPECT_EQ(lines(path("f.jsonl")).size(), 2u);
}

TEST_F(RobustnessCli, KilledRunLeavesNoPartialResult) {
  kill_mid_run(path("o"), {});
  EXPECT_FALSE(fs::exists(path("o/frames.csv")));
  EXPECT_FALSE(fs::exists(path("o/overlay.mp4")));
}

TEST_F(RobustnessCli, KilledForcedRunLeavesTheOldResultIntact) {
  ASSERT_EQ(cli("demo --frames 4 --no-video --out " + path("o")).exit_code, 0);
  const auto old = lines(path("o/frames.csv"));
  ASSERT_EQ(old.size(), 5u);
  kill_mid_run(path("o"), {"--no-video", "--force"});
  EXPECT_EQ(lines(path("o/frames.csv")), old);
  // and the next run replaces it with a complete new one
  ASSERT_EQ(cli("demo --frames 6 --no-video --force --out " + path("o")).exit_code, 0);
  EXPECT_EQ(lines(path("o/frames.csv")).size(), 7u);
}

}  // namespace
}  // namespace trailswarm
