// The trailswarm command line: outputs, exit codes, messages, help, progress and Ctrl-C.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/config.hpp"
#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"
#include "tests/test_data.hpp"
#include "tools/frame_rows.hpp"

namespace trailswarm {
namespace {

namespace fs = std::filesystem;

using testing_cli::cli;
using testing_cli::CliResult;
using testing_cli::lines;
using testing_cli::write_text;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_scratch::scratch_path(
        "trailswarm_cli_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CliTest, DemoWritesCsvVideoAndReportsSuccess) {
  const CliResult r = cli("demo --frames 60 --out " + path("demo"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("demo: success"), std::string::npos) << r.output;
  const auto rows = lines(path("demo/frames.csv"));
  ASSERT_EQ(rows.size(), 61u);
  EXPECT_EQ(
      rows[0].rfind(
          "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
          "heading_deg,confidence,ms_total",
          0),
      0u);
  cv::VideoCapture video(path("demo/overlay.mp4"));
  ASSERT_TRUE(video.isOpened());
  cv::Mat frame;
  ASSERT_TRUE(video.read(frame));
  EXPECT_EQ(frame.size(), cv::Size(640, 480));
  EXPECT_FALSE(fs::exists(path("demo/frames.partial.csv")));
}

TEST_F(CliTest, RunOnImageFolderAndOnVideoFile) {
  // An image folder, written here so the test needs no external data; name order matters.
  fs::create_directories(path("frames"));
  const CliResult demo = cli("demo --frames 8 --out " + path("demo"));
  ASSERT_EQ(demo.exit_code, 0) << demo.output;
  cv::VideoCapture video(path("demo/overlay.mp4"));
  cv::Mat frame;
  for (int i = 0; video.read(frame); ++i)
    cv::imwrite(path("frames/f" + std::to_string(100 + i) + ".png"), frame);
  const CliResult folder =
      cli("run --input " + path("frames") + " --out " + path("folder") + " --no-video");
  ASSERT_EQ(folder.exit_code, 0) << folder.output;
  EXPECT_EQ(lines(path("folder/frames.csv")).size(), 9u);
  EXPECT_FALSE(fs::exists(path("folder/overlay.mp4")));

  const CliResult from_video = cli("run --input " + path("demo/overlay.mp4") + " --out " +
                                   path("video") + " --max-frames 5 --threads 1");
  ASSERT_EQ(from_video.exit_code, 0) << from_video.output;
  EXPECT_EQ(lines(path("video/frames.csv")).size(), 6u);
  EXPECT_TRUE(fs::exists(path("video/overlay.mp4")));
}

TEST_F(CliTest, RunOnOrfdSequence) {
  TRAILSWARM_REQUIRE_DATA("orfd_sequence");
  const CliResult r = cli("run --input " + (testing_data::data_dir() / "orfd_sequence").string() +
                          " --out " + path("orfd"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = lines(path("orfd/frames.csv"));
  ASSERT_EQ(rows.size(), 7u);
  // cx, cy are in input pixels (1280x720): any found blob lies inside the frame
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::stringstream row(rows[i]);
    std::string frame, found, cx, cy;
    std::getline(row, frame, ',');
    std::getline(row, found, ',');
    std::getline(row, cx, ',');
    std::getline(row, cy, ',');
    if (found == "1") {
      EXPECT_GE(std::stod(cx), 0);
      EXPECT_LT(std::stod(cx), 1280);
      EXPECT_LT(std::stod(cy), 720);
    }
  }
}

TEST_F(CliTest, SameSeedSameCsvAcrossRunsAndThreadCounts) {
  ASSERT_EQ(cli("demo --frames 30 --no-video --threads 1 --out " + path("a")).exit_code, 0);
  ASSERT_EQ(cli("demo --frames 30 --no-video --threads 2 --out " + path("b")).exit_code, 0);
  const auto a = lines(path("a/frames.csv")), b = lines(path("b/frames.csv"));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(without_timing(a[i]), without_timing(b[i])) << i;
}

TEST_F(CliTest, ConfigDumpIsValidAndComplete) {
  const CliResult r = cli("config --dump");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  write_text(path("dumped.yaml"), r.output);
  EXPECT_EQ(Config::load(path("dumped.yaml")).dump(), Config{}.dump());
  for (const ParamInfo& p : parameter_table()) {
    const std::string name = p.key.substr(p.key.find('.') + 1);
    EXPECT_NE(r.output.find(name + ":"), std::string::npos) << p.key;
  }
}

TEST_F(CliTest, ConfigFileAndSeedAreApplied) {
  write_text(path("c.yaml"), "swarm:\n  rounds: 7\n");
  const CliResult r = cli("config --dump --seed 42 --config " + path("c.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rounds: 7"), std::string::npos);
  EXPECT_NE(r.output.find("seed: 42"), std::string::npos);
}

TEST_F(CliTest, BadInputsFailWithClearMessages) {
  write_text(path("notes.mp4"), "this is text, not a video");
  std::ofstream(path("empty.mp4")).close();
  fs::create_directories(path("no_images"));
  write_text(path("no_images/readme.txt"), "x");
  fs::create_directories(path("grey"));
  cv::imwrite(path("grey/a.png"), cv::Mat(40, 50, CV_8UC1, cv::Scalar(80)));
  fs::create_directories(path("deep"));
  cv::imwrite(path("deep/a.png"), cv::Mat(40, 50, CV_16UC3, cv::Scalar(900, 900, 900)));
  fs::create_directories(path("corrupt"));
  write_text(path("corrupt/a.png"), "not a png");
  write_text(path("bad.yaml"), "swarm:\n  rounds: -3\n");
  write_text(path("typo.yaml"), "swarm:\n  roundz: 3\n");

  const struct {
    std::string args, message;
  } cases[] = {
      {"run --input " + path("missing") + " --out " + path("o"), "does not exist"},
      {"run --input " + path("notes.mp4") + " --out " + path("o"), "cannot be opened as a video"},
      {"run --input " + path("empty.mp4") + " --out " + path("o"), "empty (0 bytes)"},
      {"run --input " + path("no_images") + " --out " + path("o"), "holds no images"},
      {"run --input " + path("grey") + " --out " + path("o"), "1-channel"},
      {"run --input " + path("deep") + " --out " + path("o"), "16-bit"},
      {"run --input " + path("corrupt") + " --out " + path("o"), "cannot be decoded"},
      {"run --input camera:x --out " + path("o"), "camera:N"},
      {"demo --out " + path("o") + " --config " + path("bad.yaml"), "swarm.rounds"},
      {"demo --out " + path("o") + " --config " + path("typo.yaml"), "swarm.roundz"},
      {"demo --out " + path("o") + " --config " + path("nope.yaml"), "cannot be opened"},
      {"demo --out " + path("o") + " --threads 0", "--threads"},
      {"demo --out " + path("o") + " --frames ten", "--frames"},
      {"run --out " + path("o"), "--input"},
      {"demo --out " + path("o") + " --bogus", "unknown option"},
      {"demo --out " + path("o") + " --snapshot " + path("o/s.txt"), "not an image type"},
      {"demo --out " + path("o") + " --snapshot-width 300", "needs --snapshot"},
      {"fly", "unknown command"},
  };
  for (const auto& c : cases) {
    const CliResult r = cli(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(path("o/frames.csv"))) << c.args;
    EXPECT_FALSE(fs::exists(path("o/frames.partial.csv"))) << c.args;
  }
}

TEST_F(CliTest, ExistingResultsAreNotOverwrittenWithoutForce) {
  ASSERT_EQ(cli("demo --frames 3 --no-video --out " + path("o")).exit_code, 0);
  write_text(path("o/frames.csv"), "precious");
  const CliResult refused = cli("demo --frames 3 --no-video --out " + path("o"));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_EQ(lines(path("o/frames.csv")), std::vector<std::string>{"precious"});
  ASSERT_EQ(cli("demo --frames 3 --no-video --force --out " + path("o")).exit_code, 0);
  EXPECT_EQ(lines(path("o/frames.csv")).size(), 4u);
}

TEST_F(CliTest, EveryCommandHasHelpWithItsOptionsAndExamples) {
  const std::map<std::string, std::vector<std::string>> options = {
      {"run",
       {"--input", "--out", "--config", "--seed", "--threads", "--max-frames", "--jsonl",
        "--mosaic", "--snapshot", "--snapshot-width", "--no-video", "--force", "Ctrl-C"}},
      {"demo",
       {"--out", "--frames", "--config", "--seed", "--threads", "--jsonl", "--mosaic", "--snapshot",
        "--no-video", "--force"}},
      {"config", {"--dump", "--markdown", "--config", "--seed"}},
      {"eval", {"--dataset", "--protocol", "--methods"}}};
  for (const auto& [command, words] : options) {
    for (const std::string& ask : {command + " --help", command + " -h", "help " + command}) {
      const CliResult r = cli(ask);
      EXPECT_EQ(r.exit_code, 0) << ask;
      EXPECT_EQ(r.output.rfind("usage: trailswarm " + command + " ", 0), 0u) << ask << r.output;
      EXPECT_NE(r.output.find("examples:\n  trailswarm " + command), std::string::npos) << ask;
      for (const std::string& word : words)
        EXPECT_NE(r.output.find(word), std::string::npos) << ask << ": " << word;
    }
  }
  // --help wins over everything else on the line, even a missing required option
  EXPECT_EQ(cli("run --out nowhere --help").exit_code, 0);
}

// One field of a CSV row.
std::string field(const std::string& row, int index) {
  std::stringstream in(row);
  std::string value;
  for (int i = 0; i <= index; ++i) std::getline(in, value, ',');
  return value;
}

TEST_F(CliTest, JsonLinesParseAndMatchTheCsv) {
  const CliResult r =
      cli("demo --frames 30 --no-video --out " + path("o") + " --jsonl " + path("j/f.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto csv = lines(path("o/frames.csv"));
  const auto json = lines(path("j/f.jsonl"));
  ASSERT_EQ(csv.size(), 31u);
  ASSERT_EQ(json.size(), csv.size() - 1);
  EXPECT_FALSE(fs::exists(path("j/f.partial.jsonl")));
  int found = 0;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const nlohmann::json object = nlohmann::json::parse(json[i]);
    const std::string& row = csv[i + 1];
    EXPECT_EQ(object["frame"].get<int>(), std::stoi(field(row, 0)));
    EXPECT_EQ(object["found"].get<bool>(), std::stoi(field(row, 1)) == 1);
    EXPECT_DOUBLE_EQ(object["cx"].get<double>(), std::stod(field(row, 2)));
    EXPECT_DOUBLE_EQ(object["cy"].get<double>(), std::stod(field(row, 3)));
    EXPECT_DOUBLE_EQ(object["area_px"].get<double>(), std::stod(field(row, 5)));
    EXPECT_DOUBLE_EQ(object["region_px"].get<double>(), std::stod(field(row, 9)));
    // heading_deg: null in JSON and an empty CSV field without a heading
    if (field(row, 10).empty())
      EXPECT_TRUE(object["heading_deg"].is_null()) << json[i];
    else
      EXPECT_DOUBLE_EQ(object["heading_deg"].get<double>(), std::stod(field(row, 10)));
    EXPECT_DOUBLE_EQ(object["confidence"].get<double>(), std::stod(field(row, 11)));
    EXPECT_DOUBLE_EQ(object["ms"]["total"].get<double>(), std::stod(field(row, 12)));
    EXPECT_EQ(object["homography"].size(), 9u);
    found += object["found"].get<bool>();
  }
  EXPECT_GT(found, 0);
}

TEST_F(CliTest, MosaicShowsTheMapsBesideTheFrameAndSnapshots) {
  const CliResult r =
      cli("demo --frames 25 --mosaic --out " + path("m") + " --snapshot " + path("m/full.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  cv::VideoCapture video(path("m/overlay.mp4"));
  cv::Mat frame;
  ASSERT_TRUE(video.read(frame));
  // 640x480 frame + two columns of 160-row panels at the map's 4:3 aspect: 2 x 213 pixels
  EXPECT_EQ(frame.size(), cv::Size(640 + 2 * 213, 480));
  const cv::Mat full = cv::imread(path("m/full.png"));
  ASSERT_EQ(full.size(), frame.size());
  // the field panel (third row, left) is not black once the trail is found
  const cv::Mat field_panel = full(cv::Rect(640, 320, 213, 160));
  EXPECT_GT(cv::countNonZero(field_panel.reshape(1) > 100), 0);

  const CliResult small = cli("demo --frames 3 --no-video --out " + path("s") + " --snapshot " +
                              path("s/small.png") + " --snapshot-width 320");
  ASSERT_EQ(small.exit_code, 0) << small.output;
  EXPECT_EQ(cv::imread(path("s/small.png")).size(), cv::Size(320, 240));
}

TEST_F(CliTest, ProgressIsPlainLinesWhenNotATerminal) {
  const CliResult r = cli("demo --frames 50 --no-video --out " + path("p"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("trailswarm: frame 25/50 (50%), "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" frames/s, ETA 0:"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
}

TEST_F(CliTest, ProgressIsABarOnATerminal) {
  int terminal = -1;
  const pid_t pid = forkpty(&terminal, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = path("bar");
    execl(TRAILSWARM_CLI, TRAILSWARM_CLI, "demo", "--frames", "30", "--no-video", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string output;
  std::array<char, 4096> buffer;
  for (ssize_t n; (n = read(terminal, buffer.data(), buffer.size())) > 0;)
    output.append(buffer.data(), n);
  int status = 0;
  waitpid(pid, &status, 0);
  close(terminal);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_NE(output.find("\r[##############################] frame 30/30 (100%)"), std::string::npos)
      << output;
  EXPECT_NE(output.find("frames/s, ETA"), std::string::npos) << output;
}

TEST_F(CliTest, SigintStopsWithCompleteValidOutputs) {
  const std::string out = path("long");
  const std::string log = path("log.txt");
  std::vector<std::string> args = {TRAILSWARM_CLI, "demo",        "--frames", "100000",
                                   "--out",        out,           "--jsonl",  out + "/f.jsonl",
                                   "--snapshot",   out + "/s.png"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, TRAILSWARM_CLI, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // wait until a few frames are written, then Ctrl-C
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (lines(out + "/frames.partial.csv").size() < 12 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  std::ifstream log_file(log);
  const std::string output((std::istreambuf_iterator<char>(log_file)), {});
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 130) << output;
  EXPECT_NE(output.find("interrupted after"), std::string::npos) << output;

  for (const char* partial :
       {"frames.partial.csv", "overlay.partial.mp4", "f.partial.jsonl", "s.partial.png"})
    EXPECT_FALSE(fs::exists(out + "/" + partial)) << partial;
  const auto csv = lines(out + "/frames.csv");
  const auto json = lines(out + "/f.jsonl");
  ASSERT_GE(csv.size(), 12u);
  const std::size_t frames = csv.size() - 1;
  EXPECT_EQ(std::count(csv.back().begin(), csv.back().end(), ','), 19) << csv.back();
  EXPECT_EQ(std::stoul(field(csv.back(), 0)), frames - 1);
  ASSERT_EQ(json.size(), frames);
  EXPECT_EQ(json.back().back(), '}');
  cv::VideoCapture video(out + "/overlay.mp4");
  ASSERT_TRUE(video.isOpened());
  std::size_t decoded = 0;
  for (cv::Mat frame; video.read(frame);) ++decoded;
  EXPECT_EQ(decoded, frames);
  EXPECT_EQ(cv::imread(out + "/s.png").size(), cv::Size(640, 480));
}

TEST_F(CliTest, HelpListsTheCommands) {
  const CliResult r = cli("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"run", "demo", "config", "--input", "--max-frames"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace trailswarm
