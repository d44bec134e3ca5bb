// The trail bench (`trailswarm eval`): the sway generator, selectors, the report writers, the
// command line, and a CI-sized run on ten YCOR stills (skipped when the data are absent).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/threads.hpp"
#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"
#include "tests/test_data.hpp"
#include "tools/eval/dataset.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/eval/report.hpp"
#include "tools/eval/sway.hpp"

namespace trailswarm::eval {
namespace {

namespace fs = std::filesystem;

const cv::Size kSource(1024, 544);  // the YCOR still size

// A synthetic still: noise with a bright wedge-shaped "trail" from the bottom centre.
struct SyntheticStill {
  cv::Mat image, trail;
};
SyntheticStill synthetic_still() {
  SyntheticStill s{cv::Mat(kSource, CV_8UC3), cv::Mat::zeros(kSource, CV_8UC1)};
  cv::RNG rng(5);
  rng.fill(s.image, cv::RNG::UNIFORM, 0, 120);
  const std::vector<cv::Point> wedge = {{380, 543}, {640, 543}, {530, 250}, {500, 250}};
  cv::fillConvexPoly(s.trail, wedge, 255);
  s.image.setTo(cv::Scalar(150, 180, 200), s.trail);
  return s;
}

cv::Point2d project(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

TEST(Sway, EveryFrameIsAPureRotationAndTheViewStaysInsideTheStill) {
  const SwayOptions options;
  const SwayCamera camera = sway_camera(kSource, options, 17);
  ASSERT_EQ(camera.rotations.size(), 60u);
  for (int t = 0; t < options.frames; ++t) {
    const cv::Matx33d h = camera.homography(t);
    const cv::Matx33d r = camera.k_output.inv() * h * camera.k_source;
    EXPECT_LT(cv::norm(r.t() * r - cv::Matx33d::eye()), 1e-9) << "frame " << t;
    EXPECT_NEAR(cv::determinant(r), 1.0, 1e-9);
    for (const cv::Point2d corner : {cv::Point2d(0, 0), {639, 0}, {0, 479}, {639, 479}}) {
      const cv::Point2d q = project(h.inv(), corner);
      EXPECT_GE(q.x, 0);
      EXPECT_GE(q.y, 0);
      EXPECT_LE(q.x, kSource.width - 1);
      EXPECT_LE(q.y, kSource.height - 1);
    }
  }
  EXPECT_LT(cv::norm(camera.rotations[0] - cv::Matx33d::eye()), 1e-12) << "starts at the still";
}

TEST(Sway, TheGeneratedMaskIsTheStillsMaskSeenThroughTheHomography) {
  const SyntheticStill still = synthetic_still();
  const SwayCamera camera = sway_camera(kSource, {}, 3);
  for (int t : {0, 20, 45}) {
    cv::Mat frame, trail;
    sway_frame(camera, t, still.image, still.trail, {640, 480}, frame, trail);
    ASSERT_EQ(trail.size(), cv::Size(640, 480));
    const cv::Matx33d h_inv = camera.homography(t).inv();
    int agree = 0;
    for (int y = 0; y < trail.rows; ++y)
      for (int x = 0; x < trail.cols; ++x) {
        const cv::Point2d q = project(h_inv, cv::Point2d(x, y));
        agree += trail.at<std::uint8_t>(y, x) ==
                 still.trail.at<std::uint8_t>(cvRound(q.y), cvRound(q.x));
      }
    // Nearest-neighbour rounding may differ on the mask boundary only.
    EXPECT_GE(agree, 0.998 * trail.total()) << "frame " << t;
    EXPECT_GT(cv::countNonZero(trail), 0.05 * trail.total());
  }
}

TEST(Sway, TheTrailMovesAQuarterOfTheWidthToBothSides) {
  for (std::uint64_t key : {0u, 1u, 2u, 99u, 123456u}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      SwayOptions options;
      options.seed = seed;
      const SwayCamera camera = sway_camera(kSource, options, key);
      const cv::Point2d centre(0.5 * (kSource.width - 1), 0.5 * (kSource.height - 1));
      double lo = 0, hi = 0;
      for (int t = 0; t < options.frames; ++t) {
        const double dx = project(camera.homography(t), centre).x - 319.5;
        lo = std::min(lo, dx);
        hi = std::max(hi, dx);
      }
      EXPECT_GE(hi, 0.25 * 640) << "key " << key << " seed " << seed;
      EXPECT_LE(lo, -0.25 * 640) << "key " << key << " seed " << seed;
    }
  }
}

TEST(Sway, DeterministicPerSeedAndStill) {
  const SwayCamera a = sway_camera(kSource, {}, 7), b = sway_camera(kSource, {}, 7);
  const SwayCamera c = sway_camera(kSource, {}, 8);
  EXPECT_EQ(cv::norm(a.homography(30) - b.homography(30)), 0.0);
  EXPECT_GT(cv::norm(a.homography(30) - c.homography(30)), 1e-3);
}

std::vector<SequenceSpec> keyed(int n) {
  std::vector<SequenceSpec> specs;
  for (int i = 0; i < n; ++i) {
    std::string name = "s";  // (not "s" + to_string: GCC 12's -Wrestrict false positive)
    specs.push_back({name += std::to_string(i), i, {}});
  }
  return specs;
}

std::vector<int> keys(const std::vector<SequenceSpec>& specs) {
  std::vector<int> k;
  for (const auto& s : specs) k.push_back(s.key);
  return k;
}

TEST(Select, SplitsStridesAndErrors) {
  EXPECT_EQ(keys(select(keyed(12), "tune")), (std::vector<int>{0, 5, 10}));
  EXPECT_EQ(keys(select(keyed(12), "report,stride:3")), (std::vector<int>{1, 4, 8}));
  EXPECT_EQ(keys(select(keyed(12), "every:4:1,first:2")), (std::vector<int>{1, 5}));
  EXPECT_EQ(keys(select(keyed(12), "name:s7")), (std::vector<int>{7}));
  for (const char* bad :
       {"tune:3", "every:0", "every:3:3", "stride:x", "first:", "bogus", "name:nope"})
    EXPECT_THROW(select(keyed(12), bad), std::invalid_argument) << bad;
}

TEST(Methods, ParsesTheListAndRejectsUnknownNames) {
  const auto methods = parse_methods("adaptive,prior,opencv-fg");
  ASSERT_EQ(methods.size(), 3u);
  EXPECT_EQ(methods[2], Method::kOpencvFg);
  EXPECT_THROW(parse_methods("adaptive,sift"), std::invalid_argument);
  EXPECT_THROW(parse_methods("prior,prior"), std::invalid_argument);
}

// Two sequences, two variants, two runs, hand-made outcomes.
Results hand_made_results() {
  Results r;
  r.sequences = {"a", "b"};
  r.variants = {"adaptive", "prior"};
  r.runs = 2;
  auto frames = [](int successes, int failures, int uncounted) {
    std::vector<FrameOutcome> unit;
    for (int i = 0; i < successes; ++i) unit.push_back({true, true, true, 1.0f, 10, 5, 5, 0});
    for (int i = 0; i < failures; ++i) unit.push_back({true, false, false, 0, 0, -1, -1, -1});
    for (int i = 0; i < uncounted; ++i) unit.push_back({false, true, false, 0, 10, 5, 5, 0.1f});
    return unit;
  };
  // [(s * variants + v) * runs + r]
  r.units = {frames(8, 2, 1), frames(6, 4, 1), frames(10, 0, 1), frames(10, 0, 1),
             frames(4, 6, 0), frames(4, 6, 0), frames(0, 10, 0), frames(0, 10, 0)};
  return r;
}

TEST(Report, SummaryComputesMeanAndSampleStdOverRuns) {
  const auto summaries = summarise(hand_made_results());
  ASSERT_EQ(summaries.size(), 2u);
  const VariantSummary& adaptive = summaries[0];
  // run 0: (8 + 4) / 20 = 60%; run 1: (6 + 4) / 20 = 50%.
  EXPECT_DOUBLE_EQ(adaptive.success.mean, 55.0);
  EXPECT_NEAR(adaptive.success.std, std::sqrt(50.0), 1e-12);
  EXPECT_EQ(adaptive.frames, 20);
  EXPECT_EQ(adaptive.uncounted, 1);
  EXPECT_DOUBLE_EQ(adaptive.false_alarm_percent, 100.0);
  EXPECT_DOUBLE_EQ(adaptive.no_blob_percent, 100.0 * 18 / 40);
  ASSERT_TRUE(adaptive.per_sequence[0].success);
  EXPECT_DOUBLE_EQ(adaptive.per_sequence[0].success->mean, 70.0);
  EXPECT_DOUBLE_EQ(summaries[1].success.mean, 50.0);
  EXPECT_DOUBLE_EQ(summaries[1].success.std, 0.0);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Report, WritersProduceTheRequiredKeysAndRows) {
  const fs::path dir = testing_scratch::scratch_path("trailswarm_test_eval_report");
  fs::remove_all(dir);
  const Results results = hand_made_results();
  const auto summaries = summarise(results);
  const ReportInfo info{"trailswarm eval ...", "ycor:x", "sway", "all", 1};
  write_json(dir / "r.json", info, results, summaries);
  write_markdown(dir / "r.md", info, results, summaries);
  write_frames_csv(dir / "f.csv", results);
  write_plot(dir / "p.png", results, summaries);

  cv::FileStorage json(read_text(dir / "r.json"), cv::FileStorage::READ | cv::FileStorage::MEMORY |
                                                      cv::FileStorage::FORMAT_JSON);
  ASSERT_TRUE(json.isOpened());
  const cv::FileNode adaptive = json["methods"]["adaptive"];
  ASSERT_TRUE(adaptive.isMap());
  EXPECT_DOUBLE_EQ(static_cast<double>(adaptive["success_mean"]), 55.0);
  EXPECT_NEAR(static_cast<double>(adaptive["success_std"]), std::sqrt(50.0), 1e-4);
  EXPECT_EQ(static_cast<int>(adaptive["frames"]), 20);
  const cv::FileNode per_sequence = adaptive["per_sequence"];
  ASSERT_EQ(per_sequence.size(), 2u);
  EXPECT_EQ(static_cast<std::string>(per_sequence[1]["name"]), "b");
  EXPECT_DOUBLE_EQ(static_cast<double>(per_sequence[1]["success_mean"]), 40.0);
  EXPECT_TRUE(per_sequence[1]["success_std"].isReal() || per_sequence[1]["success_std"].isInt());

  const std::string markdown = read_text(dir / "r.md");
  EXPECT_NE(markdown.find("| a | 10 | 70.00 ± 14.14 | 100.00 ± 0.00 |"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| **all** | 20 | **55.00 ± 7.07** | **50.00 ± 0.00** |"),
            std::string::npos);

  std::istringstream csv(read_text(dir / "f.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "sequence,frame,method,run,counted,success,found,inside_fraction,blob_area,cx,cy,"
            "centroid_error");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 11 * 4 + 10 * 4);
  EXPECT_GT(fs::file_size(dir / "p.png"), 1000u);
  fs::remove_all(dir);
}

// A seq: dataset of two short sequences made from the synthetic still.
fs::path write_seq_dataset(const std::string& name) {
  const fs::path dir = testing_scratch::scratch_path(name);
  fs::remove_all(dir);
  const SyntheticStill still = synthetic_still();
  SwayOptions options;
  options.frames = 12;
  for (int k = 0; k < 2; ++k) {
    const SwayCamera camera = sway_camera(kSource, options, k);
    Sequence sequence;
    for (int t = 0; t < options.frames; ++t) {
      sequence.frames.emplace_back();
      sequence.trails.emplace_back();
      sway_frame(camera, t, still.image, still.trail, options.size, sequence.frames.back(),
                 sequence.trails.back());
    }
    export_sequence(sequence, dir / ("seq" + std::to_string(k)));
  }
  return dir;
}

TEST(Evaluate, ResultsDoNotDependOnTheThreadCount) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_threads");
  const auto specs = open_dataset("seq:" + dir.string(), {Protocol::kRuns, {}});
  ASSERT_EQ(specs.size(), 2u);
  const std::vector<Variant> variants = {{"adaptive", Method::kAdaptive, Config{}},
                                         {"opencv-sr", Method::kOpencvSr, Config{}}};
  auto run = [&](int threads) {
    const ThreadLimit limit(threads);
    return evaluate(specs, variants, 2, false);
  };
  const Results one = run(1), two = run(2);
  ASSERT_EQ(one.units.size(), 8u);
  int found = 0;
  for (std::size_t u = 0; u < one.units.size(); ++u) {
    ASSERT_EQ(one.units[u].size(), 12u);
    for (std::size_t t = 0; t < 12; ++t) {
      EXPECT_EQ(one.units[u][t].success, two.units[u][t].success);
      EXPECT_EQ(one.units[u][t].cx, two.units[u][t].cx);
      EXPECT_EQ(one.units[u][t].area, two.units[u][t].area);
      found += one.units[u][t].found;
    }
  }
  EXPECT_GT(found, 0);
  fs::remove_all(dir);
}

using testing_cli::cli;
using testing_cli::CliResult;

// evaluate() runs the methods without a random swarm once and reports them for every run.
TEST(Evaluate, OnlyTheSwarmMethodsDependOnTheSeed) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_seeds");
  const Sequence sequence = open_dataset("seq:" + dir.string(), {Protocol::kRuns, {}})[0].load();
  auto differing = [&](Method method) {
    const Variant variant{"v", method, Config{}};
    const auto a = run_variant(sequence, variant, 0), b = run_variant(sequence, variant, 2);
    int n = 0;
    for (std::size_t t = 0; t < a.size(); ++t) n += a[t].cx != b[t].cx || a[t].area != b[t].area;
    return n;
  };
  for (Method m : {Method::kClassic, Method::kOpencvSr, Method::kOpencvFg, Method::kPrior})
    EXPECT_EQ(differing(m), 0) << method_name(m);
  EXPECT_GT(differing(Method::kAdaptive), 0);
  fs::remove_all(dir);
}

TEST(EvalCli, BadInputGivesAClearErrorAndNonZeroExit) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_cli");
  const std::string seq = " --dataset seq:" + dir.string();
  struct Case {
    std::string args, message;
    int exit_code;
  };
  const Case cases[] = {
      {"eval --dataset ycor:/no/such/dir", "dataset folder '/no/such/dir' does not exist", 1},
      {"eval --dataset kitti:/tmp", "expected ycor:<dir> or seq:<dir>", 2},
      {"eval" + seq + " --methods adaptive,sift", "unknown method 'sift'", 2},
      {"eval" + seq + " --select every:0", "selector term 'every:0'", 2},
      {"eval" + seq + " --select name:nothing", "selects nothing", 2},
      {"eval" + seq + " --protocol sway", "protocol sway needs stills", 2},
      {"eval" + seq + " --protocol wobble", "unknown protocol 'wobble'", 2},
      {"eval" + seq + " --sweep field.nope=1,2", "unknown config key 'field.nope'", 2},
      {"eval" + seq + " --sweep field.input_gain=1,-500 --methods adaptive",
       "config key 'field.input_gain'", 1},
      {"eval" + seq + " --export tmp/out", "--export expects seq:<dir>", 2},
  };
  for (const Case& c : cases) {
    const CliResult r = cli(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  fs::remove_all(dir);
}

TEST(EvalCli, SweepReportsOneColumnPerValueAndPriorOnce) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_sweep");
  const fs::path json = dir / "sweep.json";
  const CliResult r = cli("eval --dataset seq:" + dir.string() +
                          " --methods prior,classic --runs 1 --quiet --sweep field.input_gain=3,8"
                          " --json " +
                          json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_text(json);
  for (const char* label :
       {"\"prior\"", "\"classic field.input_gain=3\"", "\"classic field.input_gain=8\""})
    EXPECT_NE(text.find(label), std::string::npos) << label << "\n" << text;
  EXPECT_EQ(text.find("prior field.input_gain"), std::string::npos);
  fs::remove_all(dir);
}

// The CI subset of the trail bench: ten report-split stills, sway protocol, one seed.
TEST(EvalRealData, AdaptiveBeatsPriorAndMatchesBaseOnTenSwayedStills) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const auto specs = select(
      open_dataset("ycor:" + (testing_data::data_dir() / "ycor").string(), ProtocolOptions{}),
      "report,stride:75");
  ASSERT_EQ(specs.size(), 10u);
  const std::vector<Variant> variants = {{"adaptive", Method::kAdaptive, Config{}},
                                         {"base", Method::kBase, Config{}},
                                         {"prior", Method::kPrior, Config{}}};
  const auto summaries = summarise(evaluate(specs, variants, 1, false));
  std::cout << summary_table(summaries);
  const double adaptive = summaries[0].success.mean, base = summaries[1].success.mean,
               prior = summaries[2].success.mean;
  EXPECT_GT(summaries[0].frames, 500);
  EXPECT_GT(adaptive, prior);
  EXPECT_GE(adaptive, base - 1.0);
}

}  // namespace
}  // namespace trailswarm::eval
