// The trailswarm command line: outputs, exit codes, messages, help, progress and Ctrl-C.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <trailswarm/config.hpp>
#include <trailswarm/detector.hpp>
#include <trailswarm/version.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"
#include "tests/test_data.hpp"
#include "tools/cli.hpp"
#include "tools/demo_sequence.hpp"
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

// The options a command's parser accepts: every name of every option, "-h" and "--help"
// included, from the command's own declaration.
std::set<std::string> accepted_options(const cli::Command& command) {
  CLI::App app;
  command.declare(app);
  std::set<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_snames()) names.insert("-" + name);
    for (const std::string& name : option->get_lnames()) names.insert("--" + name);
  }
  return names;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The words of text that look like options ("--out", "-h"), in order.
std::vector<std::string> option_words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string word; in >> word;) {
    const std::size_t start = word.find_first_not_of('[');  // "[--config" in a usage line
    if (start == std::string::npos) continue;
    word = word.substr(start);
    word = word.substr(0, word.find_first_of("=,]"));  // "--sweep=k=v", "-h,", "--force]"
    if (word.size() > 1 && word[0] == '-' && std::isalpha(static_cast<unsigned char>(word.back())))
      words.push_back(word);
  }
  return words;
}

// A command's lines in `trailswarm --help`: from "  name " to the next command.
std::string overview_block(const std::string& overview, const std::string& name) {
  std::istringstream in(overview);
  std::string block;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ')
      inside = line.rfind("  " + name + " ", 0) == 0;
    else if (line.rfind("  ", 0) != 0)
      inside = false;
    if (inside) block += line + "\n";
  }
  return block;
}

// `trailswarm <command> --help` lists exactly the options the command's parser accepts, each in
// the usage line and on a line of its own with a description, and its examples use only those:
// the help cannot drift from the parser.
TEST_F(CliTest, EveryCommandsHelpListsEveryOptionItsParserAccepts) {
  ASSERT_EQ(cli::commands().size(), 5u);
  const CliResult overview = cli("--help");
  ASSERT_EQ(overview.exit_code, 0) << overview.output;
  for (const cli::Command& command : cli::commands()) {
    const std::string name = command.name;
    const std::set<std::string> accepted = accepted_options(command);
    ASSERT_GT(accepted.size(), 2u) << name;
    const CliResult r = cli(name + " --help");
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    for (const std::string& ask : {name + " -h", "help " + name})
      EXPECT_EQ(cli(ask).output, r.output) << ask;
    ASSERT_EQ(r.output.rfind("usage: trailswarm " + name + " ", 0), 0u) << r.output;
    const std::size_t options_at = r.output.find("\noptions:\n");
    const std::size_t examples_at = r.output.find("\nexamples:\n  trailswarm " + name + " ");
    ASSERT_NE(options_at, std::string::npos) << r.output;
    ASSERT_NE(examples_at, std::string::npos) << r.output;
    const std::string usage = r.output.substr(0, r.output.find("\n\n"));
    const std::string examples = r.output.substr(examples_at);

    // the option list: "  --out DIR   description", or a long label and the description below
    std::set<std::string> listed;
    const std::vector<std::string> list =
        split_lines(r.output.substr(options_at, examples_at - options_at));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string& line = list[i];
      if (line.rfind("  -", 0) != 0) continue;
      const std::size_t gap = line.find("  ", 2);
      const std::string description = gap != std::string::npos ? line.substr(gap)
                                      : i + 1 < list.size()    ? list[i + 1]
                                                               : "";
      EXPECT_NE(description.find_first_not_of(' '), std::string::npos)
          << name << ": no description for '" << line << "'";
      for (const std::string& word : option_words(line.substr(0, gap))) listed.insert(word);
    }
    EXPECT_EQ(listed, accepted) << name;
    // each accepted option (but help itself) in the usage line, and in the command's part of
    // `trailswarm --help`, which names no other option
    const std::vector<std::string> in_usage = option_words(usage);
    const std::vector<std::string> in_overview =
        option_words(overview_block(overview.output, name));
    for (const std::string& option : accepted) {
      if (option == "-h" || option == "--help") continue;
      EXPECT_NE(std::find(in_usage.begin(), in_usage.end(), option), in_usage.end())
          << name << ": " << option << " not in\n"
          << usage;
      EXPECT_NE(std::find(in_overview.begin(), in_overview.end(), option), in_overview.end())
          << name << ": " << option << " not in trailswarm --help";
    }
    for (const std::string& word : in_overview)
      EXPECT_TRUE(accepted.count(word)) << name << ": trailswarm --help shows " << word;
    // the examples run this command and use only options it accepts
    for (const std::string& word : option_words(examples))
      EXPECT_TRUE(accepted.count(word)) << name << ": the examples use " << word;
  }
  EXPECT_NE(cli("run --help").output.find("Ctrl-C"), std::string::npos);
  // --help wins over everything else on the line, even a missing required option
  EXPECT_EQ(cli("run --out nowhere --help").exit_code, 0);
}

// The library's version is the release of CMakeLists.txt's project(VERSION), with a commit as
// build metadata or nothing after it, and the command line reports exactly that.
TEST_F(CliTest, VersionIsTheReleaseOfCMakeListsAndTheCommandLinePrintsIt) {
  const std::string version(trailswarm::version());
  const std::string release = TRAILSWARM_RELEASE;
  ASSERT_EQ(version.rfind(release, 0), 0u) << version;
  EXPECT_TRUE(std::regex_match(version.substr(release.size()), std::regex("(\\+g[0-9a-f]{12})?")))
      << version;
  for (const char* ask : {"--version", "version"}) {
    const CliResult r = cli(ask);
    EXPECT_EQ(r.exit_code, 0) << ask;
    EXPECT_EQ(r.output, "trailswarm " + version + "\n") << ask;
  }
  EXPECT_NE(cli("--help").output.find("\n  version "), std::string::npos);
}

// A wrong command line exits with 2 and says what is wrong; a failure at run time exits with 1.
TEST_F(CliTest, UsageErrorsExitWithTwoAndRuntimeErrorsWithOne) {
  const struct {
    std::string args, message;
  } usage_errors[] = {
      {"demo --out " + path("o") + " --bogus", "unknown option '--bogus' for 'demo'"},
      {"demo --out " + path("o") + " stray", "unexpected argument 'stray' for 'demo'"},
      {"demo --out " + path("o") + " --threads 0", "--threads: expects an integer in [1, 256]"},
      {"demo --out " + path("o") + " --frames 2x", "--frames: expects an integer in [1, 100000]"},
      {"demo --out " + path("o") + " --seed", "--seed needs a value (N)"},
      {"demo --out " + path("o") + " --out " + path("p"), "--out given 2 times"},
      {"demo --out " + path("o") + " --mosaic=3", "--mosaic is a switch: it takes no value"},
      {"demo --out " + path("o") + " --ego-mask", "--ego-mask needs a value (F)"},
      {"run --out " + path("o"), "--input is required"},
      {"bench --mode warp", "--mode"},
      {"config", "give one of --dump or --markdown"},
      {"config --markdown --seed 2", "takes no --config or --seed"},
      {"eval --dataset ycor:/x --frames 5", "[10, 100000] for the sway protocol"},
      {"", "no command given"},
      {"version 2", "version takes no arguments"},
  };
  for (const auto& c : usage_errors) {
    const CliResult r = cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find("usage: trailswarm"), std::string::npos) << c.args << "\n" << r.output;
  }
  const CliResult missing = cli("run --input " + path("missing.mp4") + " --out " + path("o"));
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("trailswarm: error:"), std::string::npos) << missing.output;
}

// One field of a CSV row.
std::string field(const std::string& row, int index) {
  std::stringstream in(row);
  std::string value;
  for (int i = 0; i <= index; ++i) std::getline(in, value, ',');
  return value;
}

// frames.csv's fields, the empty ones included.
std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> out(1);
  for (const char c : row) {
    if (c == ',')
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

// A frames.csv row's values by column name.
std::map<std::string, std::string> columns(const std::string& row) {
  const std::vector<std::string> names = fields(csv_header()), values = fields(row);
  EXPECT_EQ(values.size(), names.size()) << row;
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i < std::min(names.size(), values.size()); ++i) out[names[i]] = values[i];
  return out;
}

// --ego-mask sets frame.ego_mask over the configuration's: the blob stays off the masked rows;
// a file the detector cannot use is an error that names the key and the file, before any output.
TEST_F(CliTest, EgoMaskKeepsTheBlobOffTheVehicleAndBadFilesFail) {
  cv::Mat hood(480, 640, CV_8U, cv::Scalar(0));
  hood.rowRange(360, 480).setTo(255);
  ASSERT_TRUE(cv::imwrite(path("hood.png"), hood));
  const CliResult plain = cli("demo --frames 40 --no-video --out " + path("plain"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const CliResult masked =
      cli("demo --frames 40 --no-video --ego-mask " + path("hood.png") + " --out " + path("m"));
  ASSERT_EQ(masked.exit_code, 0) << masked.output;
  const auto without = lines(path("plain/frames.csv")), with = lines(path("m/frames.csv"));
  ASSERT_EQ(with.size(), 41u);
  ASSERT_EQ(without.size(), with.size());
  int found = 0, differing = 0;
  for (std::size_t i = 1; i < with.size(); ++i) {
    differing += without_timing(with[i]) != without_timing(without[i]);
    if (field(with[i], 1) != "1") continue;
    ++found;
    EXPECT_LT(std::stod(field(with[i], 3)), 360) << with[i];  // cy, input pixels
  }
  EXPECT_GT(found, 20);
  EXPECT_GT(differing, 0);

  // over a configuration's mask, and "" for none
  write_text(path("camera.yaml"), "frame:\n  ego_mask: gone.png\n");
  const CliResult none = cli("demo --frames 2 --no-video --config " + path("camera.yaml") +
                             " --ego-mask '' --out " + path("none"));
  EXPECT_EQ(none.exit_code, 0) << none.output;

  write_text(path("notes.png"), "this is text, not an image");
  ASSERT_TRUE(cv::imwrite(path("deep.png"), cv::Mat(48, 64, CV_16U, cv::Scalar(900))));
  fs::create_directories(path("frames"));
  ASSERT_TRUE(cv::imwrite(path("frames/a.png"), cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 90, 60))));
  const struct {
    std::string args, file, message;
  } cases[] = {
      {"demo --frames 2", path("missing.png"), "does not exist"},
      {"demo --frames 2", path("notes.png"), "is not an image OpenCV reads"},
      {"demo --frames 2", path("deep.png"), "is not an 8-bit image"},
      {"run --input " + path("frames"), path("missing.png"), "does not exist"},
      {"demo --frames 2 --config " + path("camera.yaml"), path("deep.png"), "is not an 8-bit"},
  };
  for (const auto& c : cases) {
    const std::string args = c.args + " --ego-mask " + c.file + " --out " + path("o");
    const CliResult r = cli(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("trailswarm: error: config key 'frame.ego_mask': '" + c.file + "' " +
                            c.message),
              std::string::npos)
        << args << "\n"
        << r.output;
    EXPECT_FALSE(fs::exists(path("o/frames.csv"))) << args;
  }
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
    auto c = columns(row);
    EXPECT_DOUBLE_EQ(object["ms"]["trail"].get<double>(), std::stod(c["ms_trail"]));
    EXPECT_EQ(object["trail"]["present"].get<bool>(), c["trail_present"] == "1");
    EXPECT_DOUBLE_EQ(object["trail"]["probability"].get<double>(),
                     std::stod(c["trail_probability"]));
    if (c["centre_x_bottom"].empty())
      EXPECT_TRUE(object["trail"]["centre"].empty()) << json[i];
    else
      EXPECT_DOUBLE_EQ(object["trail"]["centre"][0][0].get<double>(),
                       std::stod(c["centre_x_bottom"]));
    found += object["found"].get<bool>();
  }
  EXPECT_GT(found, 0);
}

// A value that is not a finite number (a failed homography, a degenerate moment) is written as
// null: every line stays valid JSON.
TEST(JsonRow, NonFiniteNumbersAreNull) {
  FrameResult r;
  r.found = true;
  r.orientation_deg = NAN;
  r.max_activation = INFINITY;
  r.homography(0, 2) = -INFINITY;
  r.heading_deg = NAN;
  r.times.swarm = 2.5;
  r.centroid_input = {12.3456, 7.0};
  nlohmann::json object;
  ASSERT_NO_THROW(object = nlohmann::json::parse(json_row(r))) << json_row(r);
  EXPECT_TRUE(object["orientation_deg"].is_null());
  EXPECT_TRUE(object["max_activation"].is_null());
  EXPECT_TRUE(object["homography"][2].is_null());
  EXPECT_TRUE(object["heading_deg"].is_null());
  EXPECT_EQ(object["homography"][0].get<double>(), 1.0);
  EXPECT_EQ(object["ms"]["swarm"].get<double>(), 2.5);
  EXPECT_EQ(object["cx"].get<double>(), 12.346);  // the CSV's 3 decimals
  EXPECT_EQ(object["found"].get<bool>(), true);
}

TEST(FrameRows, TrailColumnsFollowTheOldOnesAndOnlyTimesAreDropped) {
  const std::string old_columns =
      "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
      "heading_deg,confidence,ms_total,ms_conspicuity,ms_appearance,ms_motion,ms_swarm,ms_field,"
      "ms_output,ms_learning";
  EXPECT_EQ(csv_header().rfind(old_columns + ",ms_trail,trail_present,", 0), 0u) << csv_header();
  EXPECT_EQ(without_timing(csv_header()),
            "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
            "heading_deg,confidence,trail_present,trail_probability,curvature,centre_x_bottom,"
            "left_x_bottom,right_x_bottom,centre_x_75,left_x_75,right_x_75,centre_x_50,left_x_50,"
            "right_x_50,centre_x_top,centre_y_top");
  FrameResult r;
  r.times.trail = 1.5;
  EXPECT_EQ(fields(without_timing(csv_row(r))).size(), fields(without_timing(csv_header())).size());
}

// A straight trail leaning right and narrowing, up to below the frame's middle: the samples are
// the outline's points, linear between them, and empty above its top.
TEST(FrameRows, TrailSamplesAreTheOutlineAtFixedHeights) {
  FrameResult r;
  r.input_size = cv::Size(640, 480);  // the heights are fractions of the frame's
  r.trail.present = true;
  r.trail.probability = 0.875f;
  r.trail.curvature = -1.25e-3;
  for (float y = 477.5f; y >= 289.5f; y -= 4) {  // one point per 4-pixel map row
    const float up = 477.5f - y, centre = 200 + 0.25f * up, half = 100 - 0.125f * up;
    r.trail.centre.emplace_back(centre, y);
    r.trail.left.emplace_back(centre - half, y);
    r.trail.right.emplace_back(centre + half, y);
  }
  auto c = columns(csv_row(r));
  EXPECT_EQ(c["trail_present"], "1");
  EXPECT_EQ(c["trail_probability"], "0.8750");
  EXPECT_EQ(c["curvature"], "-0.00125");
  EXPECT_EQ(c["centre_x_bottom"], "200.000");
  EXPECT_EQ(c["left_x_bottom"], "100.000");
  EXPECT_EQ(c["right_x_bottom"], "300.000");
  // 75% of 480 rows from the top is y = 359.5, 118 pixels up: halfway between two points
  EXPECT_EQ(c["centre_x_75"], "229.500");
  EXPECT_EQ(c["left_x_75"], "144.250");
  EXPECT_EQ(c["right_x_75"], "314.750");
  for (const char* above_the_top : {"centre_x_50", "left_x_50", "right_x_50"})
    EXPECT_EQ(c[above_the_top], "") << above_the_top;
  EXPECT_EQ(c["centre_x_top"], "247.000");
  EXPECT_EQ(c["centre_y_top"], "289.500");

  r.trail = TrailOutline{};  // no trail: no shape, no curvature
  c = columns(csv_row(r));
  EXPECT_EQ(c["trail_present"], "0");
  EXPECT_EQ(c["curvature"], "0");
  for (const char* shape : {"centre_x_bottom", "left_x_bottom", "right_x_bottom", "centre_x_75",
                            "centre_x_50", "centre_x_top", "centre_y_top"})
    EXPECT_EQ(c[shape], "") << shape;
}

// The outline is what TrailOutline promises: one point per map row from the bottom row up,
// inside the frame, left <= centre <= right; none without a trail.
void expect_outline_valid(const FrameResult& r) {
  const TrailOutline& t = r.trail;
  ASSERT_EQ(t.left.size(), t.centre.size());
  ASSERT_EQ(t.right.size(), t.centre.size());
  ASSERT_EQ(t.median_right.size(), t.median_left.size());
  if (!t.median_left.empty()) {
    ASSERT_EQ(t.median_left.size(), t.centre.size());
  }
  if (!t.present) {
    EXPECT_TRUE(t.centre.empty());
    EXPECT_EQ(t.curvature, 0);
    EXPECT_FALSE(r.found);
    return;
  }
  ASSERT_FALSE(t.centre.empty());
  const float width = static_cast<float>(r.mask_input.cols),
              height = static_cast<float>(r.mask_input.rows);
  const float row_height = height / static_cast<float>(r.mask_map.rows);
  EXPECT_NEAR(t.centre.front().y, height - 0.5f * row_height - 0.5f, 1e-3);  // the bottom row
  for (std::size_t k = 0; k < t.centre.size(); ++k) {
    SCOPED_TRACE("point " + std::to_string(k));
    const cv::Point2f l = t.left[k], c = t.centre[k], rt = t.right[k];
    EXPECT_EQ(l.y, c.y);
    EXPECT_EQ(rt.y, c.y);
    if (k > 0) {  // one point per map row, upwards
      EXPECT_NEAR(t.centre[k - 1].y - c.y, row_height, 1e-3);
    }
    EXPECT_LE(l.x, c.x);
    EXPECT_LE(c.x, rt.x);
    EXPECT_NEAR(c.x, 0.5f * (l.x + rt.x), 1e-3);
    EXPECT_GE(l.x, -0.5f);  // the frame spans -0.5 .. size - 0.5 in pixel-centre coordinates
    EXPECT_LE(rt.x, width - 0.5f);
    EXPECT_GE(c.y, -0.5f);
  }
}

// Values written with 3 decimals are within half the last digit of the value, plus the rounding
// of the value and of the parsed text (78.3125 is written 78.312: exactly 5e-4 off in decimal,
// a little more in binary).
constexpr double kThreeDecimals = 5e-4 + 1e-9;

// frames.csv's trail columns and the JSON line's trail object hold the result's values.
void expect_rows_match(const FrameResult& r) {
  const TrailOutline& t = r.trail;
  auto c = columns(csv_row(r));
  EXPECT_EQ(c["trail_present"], t.present ? "1" : "0");
  EXPECT_NEAR(std::stod(c["trail_probability"]), t.probability, 5e-5);
  EXPECT_NEAR(std::stod(c["confidence"]), t.probability * t.answer_probability, 5e-5);
  EXPECT_NEAR(std::stod(c["curvature"]), t.curvature, 1e-5 * std::fabs(t.curvature));
  EXPECT_NEAR(std::stod(c["ms_trail"]), r.times.trail, kThreeDecimals);
  const std::vector<cv::Point2f>* outline[] = {&t.centre, &t.left, &t.right};
  const char* sides[] = {"centre", "left", "right"};
  for (int side = 0; side < 3; ++side) {
    const std::vector<cv::Point2f>& points = *outline[side];
    const std::string bottom = c[sides[side] + std::string("_x_bottom")];
    if (points.empty()) {
      EXPECT_EQ(bottom, "");
    } else {
      EXPECT_NEAR(std::stod(bottom), points.front().x, kThreeDecimals) << sides[side];
    }
    // at a fixed height: within the x of the points less than a map row away, empty beyond
    const float row_height = static_cast<float>(r.mask_input.rows) / r.mask_map.rows;
    for (const double fraction : {0.75, 0.5}) {
      const std::string name =
          sides[side] + std::string("_x_") + std::to_string(static_cast<int>(fraction * 100));
      const double y = fraction * r.mask_input.rows - 0.5;
      const bool reached = !points.empty() && points.back().y <= y && y <= points.front().y;
      ASSERT_EQ(!c[name].empty(), reached) << name << " " << c[name];
      if (!reached) continue;
      double low = INFINITY, high = -INFINITY;
      for (const cv::Point2f& p : points) {
        if (std::fabs(p.y - y) > row_height) continue;
        low = std::min<double>(low, p.x);
        high = std::max<double>(high, p.x);
      }
      EXPECT_GE(std::stod(c[name]), low - kThreeDecimals) << name;
      EXPECT_LE(std::stod(c[name]), high + kThreeDecimals) << name;
    }
  }
  if (!t.centre.empty()) {
    EXPECT_NEAR(std::stod(c["centre_x_top"]), t.centre.back().x, kThreeDecimals);
    EXPECT_NEAR(std::stod(c["centre_y_top"]), t.centre.back().y, kThreeDecimals);
  }

  const nlohmann::json object = nlohmann::json::parse(json_row(r));
  const nlohmann::json& trail = object.at("trail");
  EXPECT_EQ(trail.at("present").get<bool>(), t.present);
  EXPECT_EQ(trail.at("probability").get<double>(), std::stod(c["trail_probability"]));
  EXPECT_NEAR(trail.at("answer_probability").get<double>(), t.answer_probability, 5e-5);
  EXPECT_EQ(trail.at("curvature").get<double>(), std::stod(c["curvature"]));
  EXPECT_EQ(object.at("ms").at("trail").get<double>(), std::stod(c["ms_trail"]));
  const std::vector<cv::Point2f>* lists[] = {&t.centre, &t.left, &t.right, &t.median_left,
                                             &t.median_right};
  const char* names[] = {"centre", "left", "right", "median_left", "median_right"};
  for (int side = 0; side < 5; ++side) {
    const std::vector<cv::Point2f>& points = *lists[side];
    const nlohmann::json& list = trail.at(names[side]);
    ASSERT_EQ(list.size(), points.size()) << names[side];
    for (std::size_t k = 0; k < points.size(); ++k) {
      ASSERT_EQ(list[k].size(), 2u);
      EXPECT_NEAR(list[k][0].get<double>(), points[k].x, kThreeDecimals) << names[side] << " " << k;
      EXPECT_NEAR(list[k][1].get<double>(), points[k].y, kThreeDecimals) << names[side] << " " << k;
    }
  }
}

// On the demo sequence, and with presence forced off (no probability reaches 1).
TEST(FrameRows, TrailOutputsHoldTheResultsOutlineOnTheDemo) {
  const demo::DemoSequence sequence(demo::DemoOptions{.frames = 30});
  for (const bool never_present : {false, true}) {
    Config config;
    if (never_present) config.trail.presence_threshold = 1;
    Detector detector(config);
    int present = 0;
    for (int i = 0; i < sequence.size(); ++i) {
      SCOPED_TRACE("frame " + std::to_string(i));
      const FrameResult& r = detector.process(sequence.frame(i).bgr);
      present += r.trail.present;
      expect_outline_valid(r);
      expect_rows_match(r);
    }
    if (never_present)
      EXPECT_EQ(present, 0);
    else
      EXPECT_GT(present, 0);
  }
}

TEST_F(CliTest, MosaicShowsTheMapsBesideTheFrameAndSnapshots) {
  const CliResult r =
      cli("demo --frames 25 --mosaic --out " + path("m") + " --snapshot " + path("m/full.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  cv::VideoCapture video(path("m/overlay.mp4"));
  cv::Mat frame;
  ASSERT_TRUE(video.read(frame));
  // 640x480 frame + two columns of four 120-row panels at the map's 4:3 aspect: 2 x 160 pixels
  EXPECT_EQ(frame.size(), cv::Size(640 + 2 * 160, 480));
  const cv::Mat full = cv::imread(path("m/full.png"));
  ASSERT_EQ(full.size(), frame.size());
  // the field panel (third row, left) and B's (fourth row, left) are not black once the trail is
  // found and its colours learned; E's (fourth row, right) is not one colour
  for (const cv::Rect panel : {cv::Rect(640, 240, 160, 120), cv::Rect(640, 360, 160, 120)})
    EXPECT_GT(cv::countNonZero(full(panel).reshape(1) > 100), 0) << panel;
  cv::Scalar mean, spread;
  cv::meanStdDev(full(cv::Rect(800, 360, 160, 120)), mean, spread);
  EXPECT_GT(spread[0] + spread[1] + spread[2], 10);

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
  // Like the real-data tests without their data: a machine without a terminal to give (a chroot
  // without /dev/pts) cannot run this test, which says so.
  if (pid < 0)
    GTEST_SKIP() << "no pseudo-terminal to run the tool on: forkpty failed ("
                 << std::strerror(errno) << "; a chroot without /dev/pts?)";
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
  const std::string header = csv_header();
  EXPECT_EQ(std::count(csv.back().begin(), csv.back().end(), ','),
            std::count(header.begin(), header.end(), ','))
      << csv.back();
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

}  // namespace
}  // namespace trailswarm
