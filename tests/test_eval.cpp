// The trail bench (`trailswarm eval`): the sway generator, selectors, the report writers, the
// command line, and a CI-sized run on ten YCOR stills (skipped when the data are absent).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <trailswarm/detector.hpp>
#include <trailswarm/threads.hpp>

#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"
#include "tests/test_data.hpp"
#include "tests/test_maps.hpp"
#include "tools/eval/dataset.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/eval/report.hpp"
#include "tools/eval/side.hpp"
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

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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

// The labels' side: the phrase's first side word, whole words only; "slightly" left or right of
// centre is centre.
TEST(Side, ThePhraseJudgedByEyeGivesTheSide) {
  EXPECT_EQ(side_seen_by_eye("trail at right edge of frame"), Side::kRight);
  EXPECT_EQ(side_seen_by_eye("trail centred and heading straight away"), Side::kCentre);
  EXPECT_EQ(side_seen_by_eye("trail at left of frame"), Side::kLeft);
  EXPECT_EQ(side_seen_by_eye("trail slightly right of centre running straight ahead"),
            Side::kCentre);
  EXPECT_EQ(side_seen_by_eye("trail left of centre running straight ahead"), Side::kLeft);
  EXPECT_EQ(side_seen_by_eye("Trail: RIGHT of the middle, bending left"), Side::kRight);
  EXPECT_EQ(side_seen_by_eye("in the center"), Side::kCentre);
  for (const char* phrase : {"", "no trail", "leftover branches", "a bright path"})
    EXPECT_THROW(side_seen_by_eye(phrase), std::invalid_argument) << phrase;
}

// The side of a centreline is its near part's (the lower third of the rows): left of 3/8 of the
// width, right of 5/8, centre between; a moving view's points are placed in the still.
TEST(Side, TheNearPartOfTheCentrelineGivesTheSide) {
  const cv::Size frame(640, 480);
  // Entering at x = 560 and leaning left as it goes up; rows 479, 469, ..., 329 are near.
  std::vector<cv::Point2f> centre;
  for (int y = 479; y >= 200; y -= 10) centre.emplace_back(560.0f - (479 - y), y);
  EXPECT_NEAR(near_position(centre, frame), 485.0 / 640, 1e-6);
  EXPECT_EQ(side_at(near_position(centre, frame)), Side::kRight);
  const cv::Matx33d shifted(1.0 / 640, 0, -0.2, 0, 1.0 / 480, 0, 0, 0, 1);  // 0.2 to the left
  EXPECT_NEAR(near_position(centre, frame, &shifted), 485.0 / 640 - 0.2, 1e-6);
  EXPECT_EQ(side_at(near_position(centre, frame, &shifted)), Side::kCentre);
  EXPECT_TRUE(std::isnan(near_position({{600, 100}, {600, 300}}, frame)));  // none near
  EXPECT_TRUE(std::isnan(near_position({}, frame)));
  EXPECT_EQ(side_at(0.374f), Side::kLeft);
  EXPECT_EQ(side_at(0.375f), Side::kCentre);
  EXPECT_EQ(side_at(0.625f), Side::kCentre);
  EXPECT_EQ(side_at(0.626f), Side::kRight);
  EXPECT_FALSE(side_at(NAN));

  cv::Mat region = cv::Mat::zeros(frame, CV_8U);
  region(cv::Rect(100, 300, 100, 180)).setTo(255);
  const std::vector<cv::Point2f> rows = region_centreline(region);
  ASSERT_EQ(rows.size(), 180u);
  EXPECT_EQ(rows.front(), cv::Point2f(149.5f, 479));
  EXPECT_EQ(rows.back(), cv::Point2f(149.5f, 300));
  EXPECT_EQ(side_at(near_position(rows, frame)), Side::kLeft);
}

// DERIVED_labels.csv (as in ../shared/data/redtail), and the files it refuses, naming the line.
TEST(Side, TheLabelsFileIsReadOrRefusedWithTheLine) {
  const fs::path dir = testing_scratch::scratch_path("trailswarm_test_side_labels");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string redtail =
      "file,rotation_label_from_name,translation_label_from_name,trailnet_expected_rot_left,"
      "trail_position_seen_by_eye\r\n"
      "rot_l.jpg,left,,0.932,trail at right edge of frame\r\n"
      "rot_c.jpg,center,,0.040,trail centred and heading straight away\r\n"
      "rot_r.jpg,right,,0.000,trail at left of frame\r\n"
      "tran_l.jpg,,left,0.011,trail slightly right of centre running straight ahead\r\n"
      "tran_r.jpg,,right,0.000,trail left of centre running straight ahead\r\n";
  testing_cli::write_text(dir / "labels.csv", redtail);
  const std::vector<SideLabel> labels = read_side_labels(dir / "labels.csv");
  ASSERT_EQ(labels.size(), 5u);
  const Side expected[] = {Side::kRight, Side::kCentre, Side::kLeft, Side::kCentre, Side::kLeft};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(labels[i].side, expected[i]) << labels[i].file;
  EXPECT_EQ(labels[3].file, "tran_l.jpg");

  const std::string rotated = "file,rotation_label_from_name,trail_position_seen_by_eye\n";
  const std::string moved = "file,translation_label_from_name,trail_position_seen_by_eye\n";
  const std::pair<std::string, std::string> bad[] = {
      {"file,where\na.jpg,left\n", "needs the columns file and trail_position_seen_by_eye"},
      {rotated + "a.jpg,,somewhere\n", "labels.csv line 2: no side (left, right or centre)"},
      {rotated + "a.jpg,left,trail at left of frame\n",
       "line 2: the rotation (left) puts the trail on the right, not 'trail at left of frame'"},
      {rotated + "a.jpg,center,trail at left of frame\n",
       "the rotation (center) puts the trail in the centre"},
      {moved + "a.jpg,right,trail right of centre\n",
       "the translation (right) puts the trail on the left or in the centre"},
      {rotated + "a.jpg,up,trail centred\n", "a name label is left, center or right, not 'up'"},
      {rotated + "a.jpg,left\n", "line 2: 2 cells for 3 columns"},
      {rotated + "a.jpg,,centre\nb.jpg,,centre\na.jpg,,left\n",
       "line 4: 'a.jpg' is labelled twice"},
      {rotated + ",,centre\n", "line 2: no file name"},
      {rotated, "no labelled image"},
      {"", "cannot read the labels"},
  };
  for (const auto& [text, message] : bad) {
    testing_cli::write_text(dir / "labels.csv", text);
    try {
      read_side_labels(dir / "labels.csv");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const DatasetError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_side_labels(dir / "missing.csv"), DatasetError);
  fs::remove_all(dir);
}

TEST(Methods, ParsesTheListAndRejectsUnknownNames) {
  const auto methods = parse_methods("adaptive,constant,colour-seg");
  ASSERT_EQ(methods.size(), 3u);
  EXPECT_EQ(methods[2], Method::kColourSeg);
  EXPECT_THROW(parse_methods("adaptive,sift"), std::invalid_argument);
  EXPECT_THROW(parse_methods("constant,constant"), std::invalid_argument);
  EXPECT_EQ(parse_methods(built_methods()).size(), method_built(Method::kOpencvSr) ? 7u : 5u);
}

// `prior`, the fixed ellipse's name before it became `constant`, is still accepted: as constant,
// with one notice that names the new method.
TEST(Methods, PriorIsADeprecatedAliasOfConstant) {
  std::vector<std::string> notices;
  const auto note = [&](const std::string& notice) { notices.push_back(notice); };
  EXPECT_EQ(parse_methods("adaptive,prior", note),
            (std::vector<Method>{Method::kAdaptive, Method::kConstant}));
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("'prior' is deprecated: use 'constant'"), std::string::npos)
      << notices[0];
  EXPECT_THROW(parse_methods("prior,constant"), std::invalid_argument);
}

// The OpenCV saliency baselines exist only in a build with contrib's saliency module; without it,
// asking for them says so.
TEST(Methods, OpencvBaselinesAreThereOrSayTheyWereNotBuilt) {
#ifdef TRAILSWARM_HAVE_OPENCV_SALIENCY
  EXPECT_TRUE(method_built(Method::kOpencvSr) && method_built(Method::kOpencvFg));
  EXPECT_EQ(parse_methods("opencv-sr,opencv-fg"),
            (std::vector<Method>{Method::kOpencvSr, Method::kOpencvFg}));
#else
  EXPECT_FALSE(method_built(Method::kOpencvSr) || method_built(Method::kOpencvFg));
  for (const char* name : {"opencv-sr", "adaptive,opencv-fg"}) {
    try {
      parse_methods(name);
      ADD_FAILURE() << name << " parsed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("was not built"), std::string::npos) << e.what();
    }
  }
  const testing_cli::CliResult r =
      testing_cli::cli("eval --dataset ycor:/no/such/dir --methods opencv-sr");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'opencv-sr' was not built"), std::string::npos) << r.output;
#endif
}

// The trail-geometry scores of one frame against hand-made masks.
TEST(Score, RegionIouPrecisionCoverageAndHeadingError) {
  const cv::Size size(100, 90);
  cv::Mat trail = cv::Mat::zeros(size, CV_8U);
  trail(cv::Rect(40, 0, 20, 90)).setTo(255);  // a vertical band: centreline heading 0
  MethodFrame frame;
  frame.found = true;
  frame.blob = cv::Mat::zeros(size, CV_8U);
  frame.blob(cv::Rect(45, 60, 10, 18)).setTo(255);  // 180 px, inside
  frame.centroid = {50, 69};
  frame.region = cv::Mat::zeros(size, CV_8U);
  frame.region(cv::Rect(50, 0, 20, 90)).setTo(255);  // half on the trail
  frame.heading = 12.5;
  FrameOutcome o = score(frame, trail);
  EXPECT_TRUE(o.counted);
  EXPECT_TRUE(o.success);
  EXPECT_NEAR(o.iou, 900.0 / 2700, 1e-6);
  EXPECT_NEAR(o.precision, 0.5, 1e-6);
  EXPECT_NEAR(o.coverage, 180.0 / 1800, 1e-6);
  EXPECT_NEAR(o.trail_heading, 0.0, 1e-6);
  EXPECT_NEAR(o.heading_error, 12.5, 1e-5);
  EXPECT_TRUE(std::isnan(o.evidence[0]));  // no maps
  // Without a heading the error is the worst, 90 degrees; an error never exceeds 90.
  frame.heading.reset();
  EXPECT_EQ(score(frame, trail).heading_error, 90.0f);
  frame.heading = -120;
  EXPECT_EQ(score(frame, trail).heading_error, 90.0f);
  // A trail without a heading (fewer than 5 rows in its lower two thirds) has no error.
  cv::Mat low = cv::Mat::zeros(size, CV_8U);
  low(cv::Rect(10, 2, 80, 20)).setTo(255);
  EXPECT_TRUE(std::isnan(score(frame, low).heading_error));
  // No blob: no coverage and no region scores.
  frame.found = false;
  frame.blob.setTo(0);
  frame.region.setTo(0);
  o = score(frame, trail);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.coverage, 0.0f);
  EXPECT_EQ(o.iou, 0.0f);
  EXPECT_EQ(o.precision, 0.0f);
}

TEST(Score, EvidenceIsEachMapsMassOnTheTrail) {
  const cv::Size map(16, 12), frame_size(64, 48);
  cv::Mat trail = cv::Mat::zeros(frame_size, CV_8U);
  trail(cv::Rect(0, 0, 16, 48)).setTo(255);  // map columns 0-3: a quarter of the area
  DebugMaps maps;
  cv::Mat uniform(map, CV_32F, cv::Scalar(1)), on_trail = cv::Mat::zeros(map, CV_32F),
                                               empty = cv::Mat::zeros(map, CV_32F);
  on_trail(cv::Rect(0, 0, 4, 12)).setTo(0.5f);
  maps.conspicuity_intensity = uniform;
  maps.conspicuity_colour = on_trail;
  maps.backprojection = empty;
  maps.pheromone_intensity = maps.pheromone_colour = maps.saliency = maps.field = uniform;
  MethodFrame frame;
  frame.blob = frame.region = cv::Mat::zeros(frame_size, CV_8U);
  frame.maps = &maps;
  const FrameOutcome o = score(frame, trail);
  EXPECT_NEAR(o.trail_share, 0.25, 1e-6);
  EXPECT_NEAR(o.evidence[0], 0.25, 1e-6);  // C^I uniform
  EXPECT_NEAR(o.evidence[1], 1.0, 1e-6);   // C^C all on the trail
  EXPECT_TRUE(std::isnan(o.evidence[2]));  // B empty
}

// colour-seg finds the synthetic still's wedge from its bottom-centre patch; constant is the
// fixed ellipse with heading 0.
TEST(Baselines, ColourSegFindsTheTrailAndConstantStaysPut) {
  const SyntheticStill still = synthetic_still();
  cv::Mat frame, trail;
  sway_frame(sway_camera(kSource, {}, 3), 0, still.image, still.trail, {640, 480}, frame, trail);
  const Sequence sequence{{frame}, {trail}};
  const FrameOutcome seg =
      run_variant(sequence, {"colour-seg", Method::kColourSeg, Config{}}, 0).front();
  EXPECT_TRUE(seg.found);
  EXPECT_GT(seg.iou, 0.8f);
  EXPECT_LT(seg.heading_error, 5.0f);
  const FrameOutcome constant =
      run_variant(sequence, {"constant", Method::kConstant, Config{}}, 0).front();
  EXPECT_TRUE(constant.found);
  EXPECT_EQ(constant.heading, 0.0f);
  EXPECT_NEAR(constant.area, CV_PI * 0.04 * 640 * 0.05 * 480, 0.08 * constant.area);
  EXPECT_FLOAT_EQ(constant.precision, constant.inside_fraction);  // its region is its blob
}

// colour-seg's region is the curving trail: its heading, fitted over the same rows as the
// trail's, matches it.
TEST(Baselines, ColourSegHeadingOfACurvingTrailIsTheTrailsHeading) {
  const testing_maps::CurvingTrail curve = testing_maps::curving_trail();
  const FrameOutcome seg = run_variant({{curve.frame}, {curve.trail}, {}, {}, {}},
                                       {"colour-seg", Method::kColourSeg, Config{}}, 0)
                               .front();
  ASSERT_GT(seg.iou, 0.95f);
  EXPECT_LT(seg.heading_error, 1.0f) << seg.heading << " vs " << seg.trail_heading;
}

// Coverage counts the blob's pixels on the trail only: a blob wholly off the trail covers none of
// it, one half on it covers that half's share.
TEST(Score, CoverageIsTheShareOfTheTrailUnderTheBlob) {
  cv::Mat trail = cv::Mat::zeros(90, 100, CV_8U);
  trail(cv::Rect(40, 0, 20, 90)).setTo(255);  // 1800 px
  MethodFrame frame;
  frame.found = true;
  frame.blob = cv::Mat::zeros(trail.size(), CV_8U);
  frame.blob(cv::Rect(0, 60, 30, 20)).setTo(255);  // 600 px, all off the trail
  frame.centroid = {15, 70};
  frame.region = frame.blob;
  EXPECT_EQ(score(frame, trail).coverage, 0.0f);
  frame.blob(cv::Rect(45, 0, 10, 30)).setTo(255);  // and 300 px on it
  EXPECT_NEAR(score(frame, trail).coverage, 300.0 / 1800, 1e-6);
}

// Region precision counts a frame without a region as 0, as the region IoU does: a method that
// gives a region on one frame of two cannot score the precision of that one alone.
TEST(Report, PrecisionCountsFramesWithoutARegionAsIouDoes) {
  cv::Mat trail = cv::Mat::zeros(90, 100, CV_8U);
  trail(cv::Rect(40, 0, 20, 90)).setTo(255);
  MethodFrame with_region, without;
  with_region.found = without.found = true;
  with_region.blob = with_region.region = trail.clone();
  without.blob = trail.clone();
  without.region = cv::Mat::zeros(trail.size(), CV_8U);
  Results r;
  r.sequences = {"s"};
  r.variants = {"m"};
  r.units = {{score(with_region, trail), score(without, trail)}};
  const VariantSummary summary = summarise(r).front();
  EXPECT_DOUBLE_EQ(summary.iou.mean, 0.5);
  EXPECT_DOUBLE_EQ(summary.precision, 0.5);
}

// Two sequences, two variants, two runs, hand-made outcomes.
Results hand_made_results() {
  Results r;
  r.sequences = {"a", "b"};
  r.variants = {"adaptive", "constant"};
  r.runs = 2;
  auto frames = [](int successes, int failures, int uncounted) {
    std::vector<FrameOutcome> unit;
    // A success: region IoU 0.8, all on the trail, blob 10% of the trail, heading 4 degrees off.
    // A failure: no blob, a region of IoU 0.2 half on the trail, no heading (90 degrees).
    auto outcome = [](bool counted, bool found, bool success) {
      FrameOutcome o;
      o.counted = counted;
      o.found = found;
      o.success = success;
      o.inside_fraction = success ? 1.0f : 0.0f;
      o.area = found ? 10 : 0;
      if (!counted) return o;
      o.iou = success ? 0.8f : 0.2f;
      o.precision = success ? 1.0f : 0.5f;
      o.coverage = success ? 0.1f : 0.0f;
      o.heading_error = success ? 4.0f : 90.0f;
      o.evidence[5] = 0.8f;  // S
      o.trail_share = 0.4f;
      return o;
    };
    for (int i = 0; i < successes; ++i) unit.push_back(outcome(true, true, true));
    for (int i = 0; i < failures; ++i) unit.push_back(outcome(true, false, false));
    for (int i = 0; i < uncounted; ++i) unit.push_back(outcome(false, true, false));
    for (std::size_t t = 0; t < unit.size(); ++t) unit[t].view_frame = static_cast<int>(t);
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

// Success per confidence decile: counted frames sorted by confidence, ten equal groups.
TEST(Report, SuccessPerConfidenceDecile) {
  Results r;
  r.sequences = {"s"};
  r.variants = {"adaptive", "constant"};
  r.runs = 1;
  r.units.resize(2);
  for (int t = 0; t < 100; ++t) {
    FrameOutcome o;
    o.counted = true;
    o.found = true;
    o.confidence = static_cast<float>((t * 37) % 100) / 100;  // 0.00 .. 0.99, shuffled
    o.success = o.confidence >= 0.7f;
    r.units[0].push_back(o);
    o.confidence = NAN;  // a baseline has none
    r.units[1].push_back(o);
  }
  FrameOutcome uncounted;  // frames with under 1% trail take no part
  uncounted.confidence = 1;
  r.units[0].push_back(uncounted);
  r.units[1].push_back(uncounted);
  const auto summaries = summarise(r);
  const auto& deciles = summaries[0].confidence_deciles;
  ASSERT_EQ(deciles.size(), 10u);
  for (int d = 0; d < 10; ++d) {
    EXPECT_EQ(deciles[d].frames, 10);
    EXPECT_FLOAT_EQ(deciles[d].lo, d / 10.0f);
    EXPECT_FLOAT_EQ(deciles[d].hi, d / 10.0f + 0.09f);
    EXPECT_DOUBLE_EQ(deciles[d].success_percent, d >= 7 ? 100.0 : 0.0) << d;
  }
  EXPECT_TRUE(summaries[1].confidence_deciles.empty());
  const std::string table = confidence_table(summaries);
  EXPECT_NE(table.find("| adaptive |"), std::string::npos) << table;
  EXPECT_EQ(table.find("constant"), std::string::npos) << table;
}

// Presence from a cold start on the frames after the first 10 of their view: trail reported on
// the trail frames, false alarms on the empty ones (also per sequence), and the empty frames the
// confidence keeps at the thresholds that keep 90% and 95% of the trail frames.
TEST(Report, PresenceSideBySideAndFalseAlarmsPerSequence) {
  Results r;
  r.sequences = {"sway/a", "no-trail/b", "no-trail/c"};
  r.variants = {"adaptive", "constant"};
  r.units.resize(6);  // [s * 2 + v]
  for (int t = 0; t < 30; ++t) {
    FrameOutcome o;
    o.view_frame = t;
    o.counted = true;  // a: settled confidences 0.05, 0.10, ..., 1.00; a trail from frame 12
    o.confidence = t < 10 ? 0.0f : static_cast<float>(t - 9) / 20;
    o.found = t >= 12;
    r.units[0].push_back(o);
    o.counted = false;  // b: confidence 0.5, blobs on the last 5 frames
    o.confidence = 0.5f;
    o.found = t >= 25;
    r.units[2].push_back(o);
    o.confidence = 0.1f;  // c: no blob
    o.found = false;
    r.units[4].push_back(o);
  }
  for (int s = 0; s < 3; ++s) {  // constant: a blob on every frame, no confidence
    r.units[s * 2 + 1] = r.units[s * 2];
    for (FrameOutcome& o : r.units[s * 2 + 1]) {
      o.found = true;
      o.confidence = NAN;
    }
  }
  const auto summaries = summarise(r);
  const VariantSummary& adaptive = summaries[0];
  EXPECT_EQ(adaptive.settled_trail, 20);
  EXPECT_EQ(adaptive.settled_empty, 40);
  EXPECT_DOUBLE_EQ(adaptive.reported_percent, 90.0);
  EXPECT_DOUBLE_EQ(adaptive.false_alarm_percent, 12.5);
  ASSERT_EQ(adaptive.presence.size(), 2u);
  // 90%: the 18th highest confidence, 0.15, keeps b's frames and not c's; 95%: 0.10 keeps both.
  EXPECT_FLOAT_EQ(adaptive.presence[0].threshold, 0.15f);
  EXPECT_DOUBLE_EQ(adaptive.presence[0].trail_kept_percent, 90.0);
  EXPECT_DOUBLE_EQ(adaptive.presence[0].empty_kept_percent, 50.0);
  EXPECT_FLOAT_EQ(adaptive.presence[1].threshold, 0.1f);
  EXPECT_DOUBLE_EQ(adaptive.presence[1].trail_kept_percent, 95.0);
  EXPECT_DOUBLE_EQ(adaptive.presence[1].empty_kept_percent, 100.0);
  EXPECT_EQ(adaptive.per_sequence[0].empty_frames, 0);
  EXPECT_EQ(adaptive.per_sequence[1].empty_frames, 20);
  EXPECT_EQ(adaptive.per_sequence[1].false_alarms, 5);
  EXPECT_EQ(adaptive.per_sequence[2].false_alarms, 0);
  EXPECT_TRUE(summaries[1].presence.empty());
  EXPECT_DOUBLE_EQ(summaries[1].reported_percent, 100.0);

  const std::string presence = presence_table(summaries);
  EXPECT_NE(presence.find("| adaptive | 20 | 90.0 | 40 | 12.5 | ≥ 0.1500 (90.0%) | 50.0 | "
                          "≥ 0.1000 (95.0%) | 100.0 |"),
            std::string::npos)
      << presence;
  EXPECT_NE(presence.find("| constant | 20 | 100.0 | 40 | 100.0 | — | — | — | — |"),
            std::string::npos)
      << presence;
  const std::string alarms = false_alarm_table(r, summaries);
  EXPECT_NE(alarms.find("| no-trail/b | 20 | 25.0 (5) | 100.0 (20) |"), std::string::npos)
      << alarms;
  EXPECT_NE(alarms.find("| no-trail/c | 20 | 0.0 (0) | 100.0 (20) |"), std::string::npos) << alarms;
  EXPECT_EQ(alarms.find("sway/a"), std::string::npos) << alarms;

  const fs::path dir = testing_scratch::scratch_path("trailswarm_test_eval_presence");
  fs::remove_all(dir);
  const ReportInfo info{"trailswarm eval ...", "ycor:x", "sway,no-trail", "tune", 1};
  write_json(dir / "r.json", info, r, summaries);
  write_markdown(dir / "r.md", info, r, summaries);
  const nlohmann::json json = nlohmann::json::parse(read_text(dir / "r.json"));
  const nlohmann::json& method = json["methods"]["adaptive"];
  EXPECT_DOUBLE_EQ(method["trail_reported_percent"].get<double>(), 90.0);
  EXPECT_EQ(method["settled_empty_frames"].get<int>(), 40);
  EXPECT_NEAR(method["presence"][0]["confidence_threshold"].get<double>(), 0.15, 1e-6);
  EXPECT_DOUBLE_EQ(method["presence"][1]["empty_kept_percent"].get<double>(), 100.0);
  EXPECT_EQ(method["per_sequence"][1]["false_alarm_frames"].get<int>(), 5);
  EXPECT_EQ(method["per_sequence"][1]["empty_frames"].get<int>(), 20);
  const std::string markdown = read_text(dir / "r.md");
  EXPECT_NE(markdown.find("## Presence from a cold start"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find(presence), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("## False alarms per sequence"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find(alarms), std::string::npos) << markdown;
  fs::remove_all(dir);
}

// The redtail: check per still and method: each run's last side, and over the frames after the
// first 10 the share on the still's side and with a trail reported.
TEST(Report, SideCheckPerStillAndMethod) {
  Results r;
  r.sequences = {"rot_l", "rot_c"};
  r.variants = {"adaptive", "constant"};
  r.sides = {Side::kRight, Side::kCentre};
  r.runs = 2;
  r.units.resize(8);  // [(s * 2 + v) * 2 + run]
  for (int t = 0; t < 15; ++t) {
    FrameOutcome o;
    o.view_frame = t;
    o.found = true;
    o.near_x = 0.8f;  // rot_l, adaptive: right; run 1 in the centre without a trail from frame 12
    r.units[0].push_back(o);
    o.near_x = t < 12 ? 0.8f : 0.5f;
    o.found = t < 12;
    r.units[1].push_back(o);
    o.near_x = NAN;  // rot_c, adaptive: no trail
    o.found = false;
    r.units[4].push_back(o);
    r.units[5].push_back(o);
    o.near_x = 0.5f;  // constant: the centre
    o.found = true;
    for (const int u : {2, 3, 6, 7}) r.units[u].push_back(o);
  }
  const auto sides = summarise_sides(r);
  ASSERT_EQ(sides.size(), 2u);
  const SideOutcome& rot_l = sides[0].stills[0];
  EXPECT_EQ(rot_l.sequence, "rot_l");
  EXPECT_EQ(rot_l.expected, Side::kRight);
  EXPECT_EQ(rot_l.last, (std::vector<std::optional<Side>>{Side::kRight, Side::kCentre}));
  EXPECT_NEAR(rot_l.last_near_x, 0.65, 1e-6);
  EXPECT_EQ(rot_l.settled, 10);
  EXPECT_DOUBLE_EQ(rot_l.on_side_percent, 70.0);
  EXPECT_DOUBLE_EQ(rot_l.reported_percent, 70.0);
  EXPECT_EQ(sides[0].stills[1].last,
            (std::vector<std::optional<Side>>{std::nullopt, std::nullopt}));
  EXPECT_EQ(sides[0].stills_on_side, 0);
  EXPECT_EQ(sides[1].stills_on_side, 1);
  EXPECT_DOUBLE_EQ(sides[1].on_side_percent, 50.0);
  EXPECT_DOUBLE_EQ(sides[0].reported_percent, 35.0);

  const std::string table = side_table(sides);
  for (const char* row :
       {"| rot_l | right | adaptive | centre ×1, right ×1 | 0.65 | 70.0 | 70.0 |",
        "| rot_c | centre | adaptive | none ×2 | — | 0.0 | 0.0 |",
        "| rot_c | centre | constant | centre ×2 | 0.50 | 100.0 | 100.0 |",
        "| adaptive | 0 of 2 | 35.0 | 35.0 |", "| constant | 1 of 2 | 50.0 | 100.0 |"})
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;

  const fs::path dir = testing_scratch::scratch_path("trailswarm_test_eval_sides");
  fs::remove_all(dir);
  const ReportInfo info{"trailswarm eval ...", "redtail:x", "static", "all", 1};
  write_side_json(dir / "r.json", info, r, sides);
  write_side_markdown(dir / "r.md", info, r, sides);
  const nlohmann::json json = nlohmann::json::parse(read_text(dir / "r.json"));
  const nlohmann::json& adaptive = json["methods"]["adaptive"];
  EXPECT_EQ(adaptive["stills_on_side"].get<int>(), 0);
  EXPECT_EQ(adaptive["stills"][0]["name"], "rot_l");
  EXPECT_EQ(adaptive["stills"][0]["side"], "right");
  EXPECT_EQ(adaptive["stills"][0]["last_frame_sides"],
            nlohmann::json::parse(R"(["right","centre"])"));
  EXPECT_TRUE(adaptive["stills"][1]["last_frame_sides"][0].is_null());
  EXPECT_TRUE(adaptive["stills"][1]["last_frame_near_x"].is_null());
  EXPECT_DOUBLE_EQ(adaptive["stills"][0]["on_side_percent"].get<double>(), 70.0);
  EXPECT_NE(read_text(dir / "r.md").find(table), std::string::npos);
  fs::remove_all(dir);
}

// False alarms count only after a view's first 10 frames; recovery is the frames from a cut back
// to a trail view until the first success.
TEST(Report, FalseAlarmsAfterTheViewSettlesAndRecoveryAfterACut) {
  Results r;
  r.sequences = {"cut"};
  r.variants = {"adaptive"};
  std::vector<FrameOutcome> unit;
  auto add = [&](int frames, bool trail, auto success_from) {
    for (int t = 0; t < frames; ++t) {
      FrameOutcome o;
      o.counted = trail;
      o.found = true;  // a blob on every frame
      o.success = trail && t >= success_from;
      o.view_frame = t;
      unit.push_back(o);
    }
  };
  add(20, true, 0);   // a trail view
  add(20, false, 0);  // a cut to a view without trail: blobs on its 10 settled frames
  add(30, true, 4);   // back: the first success 4 frames after the cut
  add(20, false, 0);
  add(20, true, 99);  // back, never a success: counts as its 20 frames
  r.units = {unit};
  const VariantSummary s = summarise(r).front();
  EXPECT_EQ(s.uncounted, 40);
  EXPECT_DOUBLE_EQ(s.false_alarm_percent, 100.0);
  unit[30].found = unit[31].found = false;  // 2 of the 20 settled frames without a blob
  r.units = {unit};
  EXPECT_DOUBLE_EQ(summarise(r).front().false_alarm_percent, 90.0);
  EXPECT_EQ(s.returns, 2);
  EXPECT_DOUBLE_EQ(s.recovery_median, 12.0);  // 4 and 20
  EXPECT_DOUBLE_EQ(s.recovered_percent, 50.0);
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

  const nlohmann::json json = nlohmann::json::parse(read_text(dir / "r.json"));
  const nlohmann::json& adaptive = json["methods"]["adaptive"];
  ASSERT_TRUE(adaptive.is_object());
  EXPECT_DOUBLE_EQ(adaptive["success_mean"].get<double>(), 55.0);
  EXPECT_NEAR(adaptive["success_std"].get<double>(), std::sqrt(50.0), 1e-12);
  EXPECT_EQ(adaptive["frames"].get<int>(), 20);
  // IoU per run: (12 x 0.8 + 8 x 0.2) / 20 = 0.56 and (10 x 0.8 + 10 x 0.2) / 20 = 0.5.
  EXPECT_NEAR(adaptive["iou_mean"].get<double>(), 0.53, 1e-6);
  EXPECT_NEAR(adaptive["precision"].get<double>(), (22 * 1.0 + 18 * 0.5) / 40, 1e-6);
  // 22 successes and 18 failures pooled: medians 4 degrees and 10% coverage; 22 / 40 within 10.
  EXPECT_DOUBLE_EQ(adaptive["heading_error_median_deg"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(adaptive["heading_within_10deg_percent"].get<double>(), 55.0);
  EXPECT_NEAR(adaptive["coverage_median_percent"].get<double>(), 10.0, 1e-5);
  EXPECT_NEAR(adaptive["evidence"]["S"].get<double>(), 0.8, 1e-6);
  EXPECT_TRUE(adaptive["evidence"]["C^I"].is_null());
  EXPECT_NEAR(adaptive["evidence"]["trail_area_share"].get<double>(), 0.4, 1e-6);
  const nlohmann::json& per_sequence = adaptive["per_sequence"];
  ASSERT_EQ(per_sequence.size(), 2u);
  EXPECT_EQ(per_sequence[1]["name"].get<std::string>(), "b");
  EXPECT_DOUBLE_EQ(per_sequence[1]["success_mean"].get<double>(), 40.0);
  EXPECT_TRUE(per_sequence[1]["success_std"].is_number());

  const std::string markdown = read_text(dir / "r.md");
  EXPECT_NE(markdown.find("| a | 10 | 70.00 ± 14.14 / 0.62 | 100.00 ± 0.00 / 0.80 |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| **all** | 20 | **55.00 ± 7.07 / 0.53** | **50.00 ± 0.00 / 0.50** |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| adaptive | 0.400 | — | — | — | — | — | 0.800 | — |"),
            std::string::npos)
      << markdown;

  std::istringstream csv(read_text(dir / "f.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "sequence,frame,method,run,counted,success,found,inside_fraction,blob_area,cx,cy,"
            "centroid_error,iou,precision,coverage,heading,trail_heading,heading_error,confidence,"
            "cue_contrast,cue_texture,cue_pheromone,cue_overlap,cue_bottom,cue_agreement,"
            "cue_interior,cue_learned,cue_similarity,cue_vegetation,cue_greener_flanks,near_x");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 11 * 4 + 10 * 4);
  EXPECT_GT(fs::file_size(dir / "p.png"), 1000u);
  fs::remove_all(dir);
}

// Names go into the JSON report as they are: a tab, a quote, a control character and a
// non-ASCII letter in a sequence name, a method label and the command line come back unchanged.
TEST(Report, JsonKeepsNamesWithControlAndNonAsciiCharacters) {
  const fs::path dir = testing_scratch::scratch_path("trailswarm_test_eval_escape");
  fs::remove_all(dir);
  const std::string odd = "a\tb\"c\x01 \xc3\xbc";  // ...c, U+0001, space, u-umlaut
  Results results = hand_made_results();
  results.sequences[0] = "seq " + odd;
  results.variants[0] = "adaptive " + odd;
  const ReportInfo info{"trailswarm eval --select '" + odd + "'", "seq:" + odd, "runs", odd, 1};
  write_json(dir / "r.json", info, results, summarise(results));
  const std::string text = read_text(dir / "r.json");
  EXPECT_NE(text.find("a\\tb\\\"c\\u0001 \xc3\xbc"), std::string::npos) << text;
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["command"], info.command);
  EXPECT_EQ(json["dataset"], info.dataset);
  ASSERT_TRUE(json["methods"].contains("adaptive " + odd)) << text;
  EXPECT_EQ(json["methods"]["adaptive " + odd]["per_sequence"][0]["name"], "seq " + odd);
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
  // an external-saliency baseline where the build has one
  const Method external = method_built(Method::kOpencvSr) ? Method::kOpencvSr : Method::kClassic;
  const std::vector<Variant> variants = {{"adaptive", Method::kAdaptive, Config{}},
                                         {method_name(external), external, Config{}}};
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

// The vehicle's pixels take no part in the score: a trail only under the vehicle is no trail,
// and a blob on the vehicle counts only by its part off the vehicle.
TEST(Evaluate, ScoringIgnoresTheEgoVehicle) {
  Sequence sequence;
  const cv::Size size(160, 120);
  sequence.frames.assign(3, cv::Mat(size, CV_8UC3, cv::Scalar::all(90)));
  cv::Mat trail = cv::Mat::zeros(size, CV_8U);
  trail(cv::Rect(60, 60, 40, 60)).setTo(255);  // the constant blob lies inside
  sequence.trails.assign(3, trail);
  const Variant constant{"constant", Method::kConstant, Config{}};
  const auto plain = run_variant(sequence, constant, 0);
  ASSERT_TRUE(plain[0].counted);
  EXPECT_TRUE(plain[0].success);
  sequence.ego_mask = cv::Mat::zeros(size, CV_8U);
  sequence.ego_mask.rowRange(60, 120).setTo(255);  // the vehicle covers the whole trail
  const auto masked = run_variant(sequence, constant, 0);
  EXPECT_FALSE(masked[0].counted);
  EXPECT_FALSE(masked[0].found);
}

// The baselines are given the vehicle, as the detector is: constant's ellipse loses its vehicle
// pixels (what is left is its blob, its centroid that part's); colour-seg learns its patch's
// colours off the vehicle and grows its region off it, so a grey hood does not carry it onto grey
// rock.
TEST(Evaluate, TheBaselinesAreGivenTheVehicle) {
  const cv::Size size(640, 480);
  cv::Mat frame(size, CV_8UC3, cv::Scalar(40, 140, 60)), trail = cv::Mat::zeros(size, CV_8U);
  trail(cv::Rect(230, 100, 180, 300)).setTo(255);
  frame.setTo(cv::Scalar(120, 150, 190), trail);
  cv::Mat vehicle = cv::Mat::zeros(size, CV_8U);
  vehicle.rowRange(390, 480).setTo(255);
  frame.setTo(cv::Scalar(128, 128, 128), vehicle);
  frame(cv::Rect(0, 250, 150, 140)).setTo(cv::Scalar(128, 128, 128));  // rock beside the hood
  const FrameOutcome seg = run_variant({{frame}, {trail}, {}, vehicle, ""},
                                       {"colour-seg", Method::kColourSeg, Config{}}, 0)
                               .front();
  EXPECT_TRUE(seg.found);
  EXPECT_GT(seg.precision, 0.99f);
  EXPECT_GT(seg.iou, 0.95f);
  // The constant ellipse (rows 336-384) with the vehicle from row 360: its upper half is left.
  vehicle.rowRange(360, 390).setTo(255);
  const FrameOutcome constant =
      run_variant({{frame}, {trail}, {}, vehicle, ""}, {"constant", Method::kConstant, Config{}}, 0)
          .front();
  EXPECT_TRUE(constant.found);
  EXPECT_NEAR(constant.cy, 360 - 4 * 24 / (3 * CV_PI), 1.0);
  EXPECT_NEAR(constant.area, CV_PI * 0.04 * 640 * 0.05 * 480 / 2, 0.08 * constant.area);
}

// A vehicle mask without pixels changes no score: the blob's area has one definition on both
// scoring paths (its pixels at frame size), here for the detector at a non-integer scale.
TEST(Evaluate, AnEmptyVehicleMaskChangesNoScore) {
  const SyntheticStill still = synthetic_still();  // 1024x544: 6.4 x 4.53 frame pixels per map px
  Sequence sequence{std::vector<cv::Mat>(6, still.image), std::vector<cv::Mat>(6, still.trail)};
  const Variant adaptive{"adaptive", Method::kAdaptive, Config{}};
  const auto plain = run_variant(sequence, adaptive, 0);
  sequence.ego_mask = cv::Mat::zeros(kSource, CV_8U);
  const auto masked = run_variant(sequence, adaptive, 0);
  ASSERT_EQ(plain.size(), masked.size());
  for (std::size_t t = 0; t < plain.size(); ++t) {
    ASSERT_TRUE(plain[t].found) << t;
    EXPECT_EQ(plain[t].found, masked[t].found) << t;
    EXPECT_EQ(plain[t].area, masked[t].area) << t;
    EXPECT_EQ(plain[t].coverage, masked[t].coverage) << t;
    EXPECT_EQ(plain[t].iou, masked[t].iou) << t;
    EXPECT_EQ(plain[t].cx, masked[t].cx) << t;
  }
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
  for (Method m : {Method::kClassic, Method::kOpencvSr, Method::kOpencvFg, Method::kConstant,
                   Method::kColourSeg})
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
      {"eval --dataset kitti:/tmp", "expected ycor:<dir>, seq:<dir> or redtail:<dir>", 2},
      {"eval" + seq + " --protocol runs,runs", "protocol 'runs' listed twice", 2},
      {"eval" + seq + " --protocol runs,", "an empty protocol name in 'runs,'", 2},
      {"eval" + seq + " --protocol runs,static --export seq:/tmp/x",
       "--export writes one protocol's sequences", 2},
      {"eval" + seq + " --methods adaptive,sift", "unknown method 'sift'", 2},
      {"eval" + seq + " --select every:0", "selector term 'every:0'", 2},
      {"eval" + seq + " --select name:nothing", "selects nothing", 2},
      {"eval" + seq + " --protocol sway", "protocol sway needs stills", 2},
      {"eval" + seq + " --protocol wobble", "unknown protocol 'wobble'", 2},
      {"eval" + seq + " --sweep field.nope=1,2", "unknown config key 'field.nope'", 2},
      {"eval" + seq + " --sweep field.input_gain=1,-500 --methods adaptive",
       "config key 'field.input_gain'", 1},
      {"eval" + seq + " --export tmp/out", "--export expects seq:<dir>", 2},
      // the sway camera moves the vehicle: a fixed mask would be in the wrong place
      {"eval --dataset ycor:" + dir.string() + " --ego-mask hood.png",
       "--ego-mask serves the static and runs protocols; the sway protocol's virtual camera", 2},
      {"eval --dataset ycor:" + dir.string() + " --protocol cut --ego-mask hood.png",
       "the cut protocol's virtual camera", 2},
      {"eval --dataset ycor:" + dir.string() + " --protocol no-trail --ego-mask auto",
       "the no-trail protocol's virtual camera", 2},
  };
  for (const Case& c : cases) {
    const CliResult r = cli(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  fs::remove_all(dir);
}

// Scripts written for `prior` keep working: the report calls it constant, stderr says so once.
TEST(EvalCli, PriorRunsAsConstantWithANotice) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_prior");
  const fs::path json = dir / "prior.json";
  const CliResult r = cli("eval --dataset seq:" + dir.string() +
                          " --methods classic,prior --runs 1 --quiet --json " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string notice = "eval: method 'prior' is deprecated: use 'constant'\n";
  const std::size_t at = r.output.find(notice);
  EXPECT_NE(at, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(notice, at + 1), std::string::npos) << r.output;
  const nlohmann::json methods = nlohmann::json::parse(read_text(json))["methods"];
  EXPECT_TRUE(methods.contains("constant")) << methods.dump();
  EXPECT_FALSE(methods.contains("prior")) << methods.dump();
  fs::remove_all(dir);
}

TEST(EvalCli, SweepReportsOneColumnPerValueAndConstantOnce) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_sweep");
  const fs::path json = dir / "sweep.json";
  const CliResult r =
      cli("eval --dataset seq:" + dir.string() +
          " --methods constant,classic --runs 1 --quiet --sweep field.input_gain=3,8"
          " --json " +
          json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_text(json);
  for (const char* label :
       {"\"constant\"", "\"classic field.input_gain=3\"", "\"classic field.input_gain=8\""})
    EXPECT_NE(text.find(label), std::string::npos) << label << "\n" << text;
  EXPECT_EQ(text.find("constant field.input_gain"), std::string::npos);
  fs::remove_all(dir);
}

// eval --ego-mask FILE: one mask for every sequence, its pixels out of the score (the vehicle
// over all but the top rows leaves too little trail to count); auto needs YCOR's labels.
TEST(EvalCli, EgoMaskFileTakesTheVehicleOutOfTheScore) {
  const fs::path dir = write_seq_dataset("trailswarm_test_eval_ego");
  cv::Mat vehicle(48, 64, CV_8U, cv::Scalar(255));
  vehicle.rowRange(0, 4).setTo(0);
  ASSERT_TRUE(cv::imwrite((dir / "vehicle.png").string(), vehicle));
  const std::string eval =
      "eval --dataset seq:" + dir.string() + " --methods constant --runs 1 --quiet --json ";
  auto uncounted = [&](const std::string& json, const std::string& options) {
    const CliResult r = cli(eval + (dir / json).string() + options);
    EXPECT_EQ(r.exit_code, 0) << options << "\n" << r.output;
    return nlohmann::json::parse(read_text(dir / json))["methods"]["constant"]["uncounted_frames"]
        .get<int>();
  };
  const int plain = uncounted("plain.json", "");
  const int masked = uncounted("masked.json", " --ego-mask " + (dir / "vehicle.png").string());
  EXPECT_LT(plain, 24);
  EXPECT_EQ(masked, 24);  // 2 sequences of 12 frames

  const CliResult missing = cli(eval + (dir / "x.json").string() + " --ego-mask /no/mask.png");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("--ego-mask: config key 'frame.ego_mask': '/no/mask.png'"),
            std::string::npos)
      << missing.output;
  const CliResult automatic = cli(eval + (dir / "x.json").string() + " --ego-mask auto");
  EXPECT_EQ(automatic.exit_code, 2) << automatic.output;
  EXPECT_NE(automatic.output.find("--ego-mask auto needs YCOR's void labels"), std::string::npos)
      << automatic.output;
  fs::remove_all(dir);
}

// A redtail: folder: two 320x240 stills, a bright trail in the middle of one and at the left of
// the other, and their labels.
fs::path write_redtail_dataset(const std::string& name) {
  const fs::path dir = testing_scratch::scratch_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [file, x] : {std::pair{"a.png", 160}, {"b.png", 50}}) {
    cv::Mat image(240, 320, CV_8UC3);
    cv::RNG rng(3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 120);
    const std::vector<cv::Point> trail = {{x - 40, 239}, {x + 40, 239}, {x + 5, 100}, {x - 5, 100}};
    cv::fillConvexPoly(image, trail, cv::Scalar(150, 180, 200));
    EXPECT_TRUE(cv::imwrite((dir / file).string(), image));
  }
  testing_cli::write_text(dir / "DERIVED_labels.csv",
                          "file,rotation_label_from_name,trail_position_seen_by_eye\n"
                          "a.png,center,trail centred\n"
                          "b.png,right,trail at left of frame\n");
  return dir;
}

// Several protocols in one report: each one's selection, names prefixed with the protocol.
TEST(Dataset, SeveralProtocolsInOneReport) {
  EXPECT_EQ(parse_protocols("sway,no-trail"),
            (std::vector<Protocol>{Protocol::kSway, Protocol::kNoTrail}));
  for (const char* bad : {"sway,sway", "sway,", ",sway", "sway,,cut", "wobble", ""})
    EXPECT_THROW(parse_protocols(bad), std::invalid_argument) << bad;
  const fs::path dir = write_redtail_dataset("trailswarm_test_eval_protocols");
  const std::string redtail = "redtail:" + dir.string();
  ProtocolOptions options;
  options.sway.frames = 12;
  auto names = [](const std::vector<SequenceSpec>& specs) {
    std::vector<std::string> n;
    for (const SequenceSpec& spec : specs) n.push_back(spec.name);
    return n;
  };
  EXPECT_EQ(names(open_protocols(redtail, options, {Protocol::kStatic}, "all")),
            (std::vector<std::string>{"a", "b"}));
  const auto both =
      open_protocols(redtail, options, {Protocol::kStatic, Protocol::kSway}, "name:b");
  EXPECT_EQ(names(both), (std::vector<std::string>{"static/b", "sway/b"}));
  const Sequence still = both[0].load(), swayed = both[1].load();
  EXPECT_EQ(still.frames.size(), 12u);
  EXPECT_TRUE(still.to_still.empty());
  EXPECT_TRUE(swayed.trails.empty());
  ASSERT_EQ(swayed.to_still.size(), 12u);
  EXPECT_EQ(swayed.side, Side::kLeft);
  // Frame 0 of the sway looks at the still's centre.
  const cv::Vec3d centre = swayed.to_still[0] * cv::Vec3d(319.5, 239.5, 1);
  EXPECT_NEAR(centre[0] / centre[2], 0.5, 0.01);
  try {
    open_protocols(redtail, options, {Protocol::kStatic, Protocol::kSway}, "name:c");
    ADD_FAILURE() << "selected something";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("selects nothing (protocol static)"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// eval --dataset redtail:DIR: the side table, 30 frames by default; what it cannot do it refuses.
TEST(EvalCli, RedtailSideCheck) {
  const fs::path dir = write_redtail_dataset("trailswarm_test_eval_redtail");
  const std::string eval = "eval --dataset redtail:" + dir.string() + " --runs 1 --quiet";
  const CliResult r = cli(eval + " --methods constant --json " + (dir / "r.json").string() +
                          " --markdown " + (dir / "r.md").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| b | left | constant | centre ×1 | 0.50 | 0.0 | 100.0 |"),
            std::string::npos)
      << r.output;
  const nlohmann::json json = nlohmann::json::parse(read_text(dir / "r.json"));
  EXPECT_EQ(json["protocol"], "static");
  const nlohmann::json& constant = json["methods"]["constant"];
  EXPECT_EQ(constant["stills_on_side"].get<int>(), 1);
  EXPECT_EQ(constant["stills"][0]["side"], "centre");
  EXPECT_EQ(constant["stills"][1]["side"], "left");
  EXPECT_EQ(constant["stills"][0]["settled_frames"].get<int>(), 20);  // 30 frames, 10 settling
  EXPECT_NE(read_text(dir / "r.md").find("| constant | 1 of 2 | 50.0 | 100.0 |"),
            std::string::npos);

  const CliResult swayed = cli(eval + " --methods constant --protocol static,sway --frames 12");
  ASSERT_EQ(swayed.exit_code, 0) << swayed.output;
  EXPECT_NE(swayed.output.find("| sway/b | left | constant |"), std::string::npos) << swayed.output;

  fs::create_directories(dir / "empty");
  const std::pair<std::string, std::string> bad[] = {
      {" --protocol no-trail", "protocol no-trail needs trail masks"},
      {" --plot p.png", "--plot needs trail masks"},
      {" --gallery g", "--gallery needs trail masks"},
      {" --export seq:x", "--export needs trail masks"},
      {" --protocol sway --frames 5", "--frames expects an integer in [10, 100000]"},
  };
  for (const auto& [options, message] : bad) {
    const CliResult e = cli(eval + options);
    EXPECT_EQ(e.exit_code, 2) << options << "\n" << e.output;
    EXPECT_NE(e.output.find(message), std::string::npos) << options << "\n" << e.output;
  }
  const CliResult no_labels = cli("eval --dataset redtail:" + (dir / "empty").string());
  EXPECT_EQ(no_labels.exit_code, 1) << no_labels.output;
  EXPECT_NE(no_labels.output.find("cannot read the labels"), std::string::npos) << no_labels.output;
  fs::remove(dir / "b.png");
  const CliResult no_image = cli(eval);
  EXPECT_EQ(no_image.exit_code, 1) << no_image.output;
  EXPECT_NE(no_image.output.find("b.png', labelled in DERIVED_labels.csv, does not exist"),
            std::string::npos)
      << no_image.output;
  fs::remove_all(dir);
}

// no-trail: the 22 stills with under 0.1% trail; cut: the others, trail / no trail / trail.
TEST(EvalRealData, NoTrailAndCutProtocolsFromTheClassFractions) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::string ycor = "ycor:" + (testing_data::data_dir() / "ycor").string();
  ProtocolOptions options;
  options.protocol = Protocol::kNoTrail;
  options.sway.frames = 12;
  const auto without = open_dataset(ycor, options);
  EXPECT_EQ(without.size(), 22u);
  const Sequence quiet = without.front().load();
  ASSERT_EQ(quiet.frames.size(), 12u);
  for (const cv::Mat& trail : quiet.trails)
    EXPECT_LT(cv::countNonZero(trail), 0.001 * trail.total());
  options.protocol = Protocol::kCut;
  const auto cuts = open_dataset(ycor, options);
  EXPECT_EQ(cuts.size(), 931u - 22u);
  const Sequence cut = select(cuts, "name:iid000000").front().load();
  ASSERT_EQ(cut.frames.size(), 36u);
  ASSERT_EQ(cut.view_frame.size(), 36u);
  for (int t = 0; t < 36; ++t) EXPECT_EQ(cut.view_frame[t], t % 12) << t;
  EXPECT_GT(cv::countNonZero(cut.trails[0]), 0.1 * cut.trails[0].total());
  EXPECT_LT(cv::countNonZero(cut.trails[12]), 0.001 * cut.trails[12].total());
  EXPECT_GT(cv::countNonZero(cut.trails[24]), 0.1 * cut.trails[24].total());
}

// --ego-mask auto: the hood mount's mask covers the hood rows at the bottom centre, the other
// mount's a sliver; each static sequence carries its mount's mask, and the sway protocol refuses.
TEST(EvalRealData, AutoEgoMasksPerCameraMount) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::string ycor = "ycor:" + (testing_data::data_dir() / "ycor").string();
  ProtocolOptions options;
  options.protocol = Protocol::kStatic;
  options.sway.frames = 3;
  options.ego_mask = "auto";
  options.ego_mask_dir = testing_scratch::scratch_path("trailswarm_test_ego_masks");
  const auto specs = open_dataset(ycor, options);
  const cv::Mat hood = cv::imread((options.ego_mask_dir / "ego-mask-hood.png").string(), 0);
  const cv::Mat low = cv::imread((options.ego_mask_dir / "ego-mask-low.png").string(), 0);
  ASSERT_FALSE(hood.empty());
  ASSERT_FALSE(low.empty());
  const auto share = [](const cv::Mat& m) { return cv::countNonZero(m) / double(m.total()); };
  EXPECT_GT(share(hood), 0.03);
  EXPECT_LT(share(hood), 0.2);
  EXPECT_LT(share(low), 0.025);
  EXPECT_TRUE(hood.at<std::uint8_t>(hood.rows - 40, hood.cols / 2));
  EXPECT_FALSE(low.at<std::uint8_t>(low.rows - 40, low.cols / 2));
  EXPECT_FALSE(hood.at<std::uint8_t>(hood.rows / 2, hood.cols / 2));
  // Each sequence's mask is its mount's, and the still's void lies mostly under it.
  int with_hood = 0;
  for (const SequenceSpec& spec : select(specs, "stride:50")) {
    const Sequence sequence = spec.load();
    ASSERT_FALSE(sequence.ego_mask.empty()) << spec.name;
    ASSERT_EQ(sequence.ego_mask.size(), sequence.frames.front().size());
    const bool is_hood = sequence.ego_mask_file.find("hood") != std::string::npos;
    with_hood += is_hood;
    const cv::Mat labels =
        cv::imread((testing_data::data_dir() / "ycor/train" / spec.name / "labels.png").string());
    const cv::Mat vehicle = ycor_void_mask(labels);
    EXPECT_EQ(is_hood, ycor_mount(vehicle) == Mount::kHood) << spec.name;
    if (is_hood) {
      EXPECT_GT(cv::countNonZero(vehicle & sequence.ego_mask), 0.8 * cv::countNonZero(vehicle))
          << spec.name;
    }
  }
  EXPECT_GT(with_hood, 0);
  options.protocol = Protocol::kSway;
  EXPECT_THROW(open_dataset(ycor, options), std::invalid_argument);
  fs::remove_all(options.ego_mask_dir);
}

// --ego-mask auto without a folder: the masks go to a temporary folder of their own, which lasts
// as long as any of the sequences opened with them and is removed after the last.
TEST(EvalRealData, TemporaryEgoMasksGoWithTheLastSequence) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::string ycor = "ycor:" + (testing_data::data_dir() / "ycor").string();
  ProtocolOptions options;
  options.protocol = Protocol::kStatic;
  options.sway.frames = 2;
  options.ego_mask = "auto";
  std::optional<SequenceSpec> kept;
  fs::path folder;
  {
    const auto specs = open_dataset(ycor, options);
    const auto other = open_dataset(ycor, options);  // a second call: a folder of its own
    kept = specs.front();
    folder = fs::path(kept->load().ego_mask_file).parent_path();
    const fs::path other_folder = fs::path(other.front().load().ego_mask_file).parent_path();
    ASSERT_FALSE(folder.empty());
    EXPECT_NE(folder, other_folder);
    EXPECT_TRUE(fs::exists(folder));
  }
  EXPECT_TRUE(fs::exists(folder)) << "removed while a sequence still needs it";
  EXPECT_FALSE(kept->load().ego_mask.empty());
  kept.reset();
  EXPECT_FALSE(fs::exists(folder)) << "left behind: " << folder;
}

// The adaptive detector with the preset examples/configs/NAME.yaml, labelled NAME.
Variant preset(const std::string& name) {
  const fs::path file = fs::path(TRAILSWARM_SOURCE_DIR) / "examples/configs" / (name + ".yaml");
  return {name, Method::kAdaptive, Config::load(file.string())};
}

// The presets in examples/configs do what their comments promise, on a few YCOR stills (30-frame
// views): long-walk a larger blob and fewer false alarms than the defaults, trail-evidence far
// fewer false alarms on views without a trail than the defaults. The defaults' vegetation cues
// keep theirs: without them a blob ignites on nearly every view without a trail, with them on
// far fewer, while success on the trail views stays within 2 points. empty-views, far fewer false
// alarms than the defaults at the same success.
TEST(EvalRealData, PresetsKeepTheirPromises) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::string ycor = "ycor:" + (testing_data::data_dir() / "ycor").string();
  Config no_vegetation;
  no_vegetation.trail.presence_vegetation = no_vegetation.trail.presence_greener_flanks = 0;
  const std::vector<Variant> variants = {{"defaults", Method::kAdaptive, Config{}},
                                         preset("long-walk"),
                                         preset("trail-evidence"),
                                         {"no vegetation cues", Method::kAdaptive, no_vegetation},
                                         preset("empty-views")};
  ProtocolOptions options;
  options.sway.frames = 30;
  const auto trail = summarise(
      evaluate(select(open_dataset(ycor, options), "report,stride:100"), variants, 1, false));
  options.protocol = Protocol::kNoTrail;
  const auto no_trail =
      summarise(evaluate(select(open_dataset(ycor, options), "stride:4"), variants, 1, false));
  std::cout << summary_table(trail) << summary_table(no_trail);
  ASSERT_GT(trail[0].frames, 150);
  ASSERT_GT(no_trail[0].uncounted, 150);
  EXPECT_GT(trail[1].coverage_median, 2 * trail[0].coverage_median);
  EXPECT_LT(no_trail[1].false_alarm_percent, no_trail[0].false_alarm_percent - 20);
  EXPECT_LT(no_trail[2].false_alarm_percent, no_trail[0].false_alarm_percent - 30);
  EXPECT_GT(no_trail[3].false_alarm_percent, 90);
  EXPECT_LT(no_trail[0].false_alarm_percent, no_trail[3].false_alarm_percent - 30);
  EXPECT_GT(trail[0].success.mean, trail[3].success.mean - 2);
  EXPECT_LT(no_trail[4].false_alarm_percent, no_trail[0].false_alarm_percent - 15);
  EXPECT_GT(trail[4].success.mean, trail[0].success.mean - 2);
}

// examples/configs/short-runs.yaml and empty-views.yaml keep their promise on YCOR's runs of
// consecutive stills (24 of them, without the ego mask): far more frames succeed than with the
// defaults, which keep the first still's appearance and then judge the next stills absent.
TEST(EvalRealData, ShortRunsPresetSucceedsOnRuns) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  const std::string ycor = "ycor:" + (testing_data::data_dir() / "ycor").string();
  const std::vector<Variant> variants = {
      {"defaults", Method::kAdaptive, Config{}}, preset("short-runs"), preset("empty-views")};
  ProtocolOptions options;
  options.protocol = Protocol::kRuns;
  const auto runs = summarise(
      evaluate(select(open_dataset(ycor, options), "report,stride:4"), variants, 1, false));
  std::cout << summary_table(runs);
  ASSERT_GT(runs[0].frames, 150);
  EXPECT_GT(runs[1].success.mean, runs[0].success.mean + 10);
  EXPECT_GT(runs[1].iou.mean, runs[0].iou.mean + 0.1);
  EXPECT_GT(runs[2].success.mean, runs[0].success.mean + 10);
}

// The redtail: check on the five real stills: the labels give right, centre, left, centre and
// left (rot_l, rot_c, rot_r, tran_l, tran_r); the constant ellipse is always in the centre; the
// detector's figures are those of its own results (the trail model's centreline and found) on the
// still seen 30 times from a cold start.
TEST(EvalRealData, RedtailSideCheckOnTheFiveStills) {
  TRAILSWARM_REQUIRE_DATA("redtail");
  const fs::path dir = testing_data::data_dir() / "redtail";
  ProtocolOptions options;
  options.protocol = Protocol::kStatic;
  options.sway.frames = 30;
  const auto specs = open_dataset("redtail:" + dir.string(), options);
  const std::vector<Variant> variants = {{"adaptive", Method::kAdaptive, Config{}},
                                         {"constant", Method::kConstant, Config{}}};
  const auto sides = summarise_sides(evaluate(specs, variants, 1, false));
  std::cout << side_table(sides);
  ASSERT_EQ(sides[0].stills.size(), 5u);
  const std::pair<const char*, Side> expected[] = {{"rot_l", Side::kRight},
                                                   {"rot_c", Side::kCentre},
                                                   {"rot_r", Side::kLeft},
                                                   {"tran_l", Side::kCentre},
                                                   {"tran_r", Side::kLeft}};
  for (int i = 0; i < 5; ++i) {
    const SideOutcome& adaptive = sides[0].stills[i];
    ASSERT_EQ(adaptive.sequence, expected[i].first);
    EXPECT_EQ(adaptive.expected, expected[i].second) << adaptive.sequence;
    EXPECT_EQ(sides[1].stills[i].last, (std::vector<std::optional<Side>>{Side::kCentre}));
    const cv::Mat still = cv::imread((dir / (adaptive.sequence + ".jpg")).string());
    Config config;
    config.model = Model::kAdaptive;
    config.saliency = SaliencySource::kSwarm;
    Detector detector(config);
    int reported = 0;
    float near_x = NAN;
    for (int t = 0; t < 30; ++t) {
      const FrameResult& r = detector.process(still);
      reported += t >= kSettleFrames && r.found;
      near_x = near_position(r.trail.centre, still.size());
    }
    EXPECT_EQ(adaptive.settled, 20);
    EXPECT_DOUBLE_EQ(adaptive.reported_percent, 100.0 * reported / 20) << adaptive.sequence;
    ASSERT_EQ(adaptive.last.size(), 1u);
    EXPECT_EQ(adaptive.last[0], side_at(near_x)) << adaptive.sequence;
    if (!std::isnan(near_x)) {
      EXPECT_FLOAT_EQ(adaptive.last_near_x, near_x) << adaptive.sequence;
    }
  }
  EXPECT_EQ(sides[1].stills_on_side, 2);
}

// Presence beside views without a trail, in one report: swayed stills with a trail and the
// no-trail stills, from a cold start; the confidence cuts need both.
TEST(EvalRealData, PresenceOfTrailViewsBesideViewsWithoutATrail) {
  TRAILSWARM_REQUIRE_DATA("ycor/train");
  ProtocolOptions options;
  options.sway.frames = 20;
  const auto specs = open_protocols("ycor:" + (testing_data::data_dir() / "ycor").string(), options,
                                    {Protocol::kSway, Protocol::kNoTrail}, "every:100");
  // iids 0, 100, 200, 300, 700, 1100, 1200, 1300 swayed; 500, which has no trail, only once
  ASSERT_EQ(specs.size(), 9u);
  EXPECT_EQ(specs.front().name, "sway/iid000000");
  EXPECT_EQ(specs[4].name, "sway/iid000700");
  EXPECT_EQ(specs.back().name, "no-trail/iid000500");
  const auto summaries =
      summarise(evaluate(specs, {{"adaptive", Method::kAdaptive, Config{}}}, 1, false));
  std::cout << presence_table(summaries);
  const VariantSummary& s = summaries.front();
  EXPECT_GT(s.settled_trail, 50);
  EXPECT_EQ(s.per_sequence.back().empty_frames, 10);  // and the swayed views' frames without trail
  EXPECT_GE(s.settled_empty, 10);
  ASSERT_EQ(s.presence.size(), 2u);
  EXPECT_GE(s.presence[0].trail_kept_percent, 90.0);
  EXPECT_GE(s.presence[1].trail_kept_percent, 95.0);
  EXPECT_GE(s.presence[1].empty_kept_percent, s.presence[0].empty_kept_percent);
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
                                         {"constant", Method::kConstant, Config{}}};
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
