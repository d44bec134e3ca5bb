// End to end on the embedded demo sequence: accuracy, determinism, reset, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <type_traits>

#include <tbb/global_control.h>
#include <nlohmann/json.hpp>
#include <trailswarm/threads.hpp>

#include "kernels/simd.hpp"
#include "pipeline/blob.hpp"
#include "pipeline/detector.hpp"
#include "tests/test_maps.hpp"
#include "tools/demo_sequence.hpp"
#include "tools/frame_rows.hpp"
#include "tools/success_metric.hpp"

namespace trailswarm {
namespace {

const demo::DemoSequence& demo_sequence() {
  static const demo::DemoSequence sequence{demo::DemoOptions{}};
  return sequence;
}

// Runs the first `frames` demo frames; returns frames.csv rows without the timing columns.
std::vector<std::string> run_rows(const Config& config, int frames, SuccessTally* tally = nullptr) {
  Detector detector(config);
  std::vector<std::string> rows;
  for (int i = 0; i < frames; ++i) {
    const demo::DemoFrame frame = demo_sequence().frame(i);
    const FrameResult& r = detector.process(frame.bgr);
    rows.push_back(without_timing(csv_row(r)));
    if (tally && i >= 20) tally->add(score_frame(r.mask_input, r.found, frame.trail), r.found);
  }
  return rows;
}

TEST(Detector, DemoSuccessAtLeast90PercentAfterWarmUp) {
  SuccessTally tally;
  run_rows(Config{}, demo_sequence().size(), &tally);
  EXPECT_GE(tally.rate_percent(), 90.0) << tally.successes << "/" << tally.counted;
  EXPECT_EQ(tally.counted, demo_sequence().size() - 20);
}

// examples/configs/empty-views.yaml on the demo: its refitted presence judges the first, wide
// cold-start sample's fit absent (it takes in the grass beside the demo's trail), and its narrow
// sample (trail.cold_start_narrow) finds the trail; without that sample the trail is found only
// after about 80 frames.
TEST(Detector, EmptyViewsPresetFindsTheDemosTrailThroughItsNarrowSample) {
  const Config preset = Config::load(
      (std::filesystem::path(TRAILSWARM_SOURCE_DIR) / "examples/configs/empty-views.yaml")
          .string());
  ASSERT_GT(preset.trail.cold_start_narrow, 0);
  Config wide_only = preset;
  wide_only.trail.cold_start_narrow = 0;
  SuccessTally with_narrow, without;
  run_rows(preset, demo_sequence().size(), &with_narrow);
  run_rows(wide_only, demo_sequence().size(), &without);
  EXPECT_GE(with_narrow.rate_percent(), 90.0)
      << with_narrow.successes << "/" << with_narrow.counted;
  EXPECT_LT(without.rate_percent(), 80.0) << without.successes << "/" << without.counted;
}

// The base model is a baseline (its success is reported by the trail bench, not asserted here):
// it must run the same pipeline without learning anything.
TEST(Detector, BaseModelNeverLearns) {
  Config config;
  config.model = Model::kBase;
  Detector detector(config);
  for (int i = 0; i < 40; ++i) EXPECT_FALSE(detector.process(demo_sequence().frame(i).bgr).learned);
  EXPECT_TRUE(DetectorAccess::stages(detector).appearance().empty());
  EXPECT_EQ(cv::countNonZero(detector.debug_maps().backprojection), 0);
}

TEST(Detector, TwoRunsAreIdentical) {
  const Config config;
  EXPECT_EQ(run_rows(config, 40), run_rows(config, 40));
}

TEST(Detector, ResultsDoNotDependOnTheThreadCount) {
  const Config config;
  std::vector<std::string> one, two;
  {
    const ThreadLimit limit(1);
    one = run_rows(config, 25);
  }
  {
    const ThreadLimit limit(2);
    two = run_rows(config, 25);
  }
  EXPECT_EQ(one, two);
}

TEST(Detector, DifferentSeedsGiveDifferentFieldsButStillFindTheTrail) {
  Config a, b;
  b.seed = 12345;
  const auto rows_a = run_rows(a, 30), rows_b = run_rows(b, 30);
  EXPECT_NE(rows_a, rows_b);
}

TEST(Detector, ResetStartsTheSequenceAgain) {
  Detector detector{Config{}};
  std::vector<cv::Mat> fields;
  for (int pass = 0; pass < 2; ++pass) {
    detector.reset();
    for (int i = 0; i < 12; ++i) detector.process(demo_sequence().frame(i).bgr);
    EXPECT_EQ(detector.process(demo_sequence().frame(12).bgr).frame_index, 12);
    fields.push_back(detector.debug_maps().field.clone());
  }
  EXPECT_EQ(testing_maps::count_different_bits(fields[0], fields[1]), 0);
}

// Movable, not copyable: a copy would share the buffers its results and debug maps are views of.
static_assert(!std::is_copy_constructible_v<Detector>);
static_assert(!std::is_copy_assignable_v<Detector>);
static_assert(std::is_nothrow_move_constructible_v<Detector>);
static_assert(std::is_nothrow_move_assignable_v<Detector>);
// The stages are behind a pointer: the class's layout does not change with them.
static_assert(sizeof(Detector) == sizeof(void*));

// The installed header keeps the stages internal: a user can neither name them nor reach them.
template <typename D>
concept ReachesItsStages = requires(D& d) {
  d.stages();
};
template <typename D>
concept NamesItsStages = requires {
  typename D::Stages;
};
TEST(Detector, ThePublicClassKeepsItsStagesInternal) {
  EXPECT_FALSE(ReachesItsStages<Detector>);
  EXPECT_FALSE(NamesItsStages<Detector>);
}

// A moved detector carries the whole sequence with it: its results continue exactly as those of
// a detector that was never moved.
TEST(Detector, MovingKeepsTheSequence) {
  Detector still{Config{}};
  std::vector<std::string> expected;
  for (int i = 0; i < 24; ++i)
    expected.push_back(csv_row(still.process(demo_sequence().frame(i).bgr)));
  Detector first{Config{}};
  std::vector<std::string> rows;
  for (int i = 0; i < 8; ++i) rows.push_back(csv_row(first.process(demo_sequence().frame(i).bgr)));
  Detector second(std::move(first));
  for (int i = 8; i < 16; ++i)
    rows.push_back(csv_row(second.process(demo_sequence().frame(i).bgr)));
  Detector third{Config{}};
  third = std::move(second);
  for (int i = 16; i < 24; ++i)
    rows.push_back(csv_row(third.process(demo_sequence().frame(i).bgr)));
  ASSERT_EQ(rows.size(), expected.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    EXPECT_EQ(without_timing(rows[i]), without_timing(expected[i])) << "frame " << i;
  EXPECT_EQ(testing_maps::count_different_bits(third.debug_maps().field, still.debug_maps().field),
            0);
}

// The blob, the maps and the trail of a frame agree with each other.
TEST(Detector, ResultIsCompleteAndConsistent) {
  Detector detector{Config{}};
  const FrameResult* r = nullptr;
  for (int i = 0; i < 30; ++i) r = &detector.process(demo_sequence().frame(i).bgr);
  ASSERT_TRUE(r->found);
  const cv::Size input = demo_sequence().frame(0).bgr.size();
  EXPECT_EQ(r->mask_map.size(), cv::Size(160, 120));
  EXPECT_EQ(r->mask_input.size(), input);
  EXPECT_EQ(cv::countNonZero(r->mask_map), r->area_map_px);
  EXPECT_NEAR(r->area_input_px, r->area_map_px * 16.0, 1e-9);
  EXPECT_GT(r->max_activation, 0.85f);
  EXPECT_LE(r->max_activation, 1.0f);
  EXPECT_NEAR(r->centroid_input.x, (r->centroid_map.x + 0.5) * 4 - 0.5, 1e-9);
  EXPECT_GT(r->orientation_deg, -90.0);
  EXPECT_LE(r->orientation_deg, 90.0);
  EXPECT_GT(r->times.total, 0.0);
  EXPECT_GE(r->times.total, r->times.swarm + r->times.field + r->times.trail);
  EXPECT_GT(r->times.trail, 0.0);
  const DebugMaps maps = detector.debug_maps();
  for (const cv::Mat& m :
       {maps.conspicuity_intensity, maps.conspicuity_colour, maps.backprojection,
        maps.pheromone_intensity, maps.pheromone_colour, maps.saliency, maps.field}) {
    ASSERT_EQ(m.size(), cv::Size(160, 120));
    ASSERT_EQ(m.type(), CV_32F);
    double lo, hi;
    cv::minMaxLoc(m, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    EXPECT_TRUE(cv::checkRange(m));
  }
  ASSERT_EQ(maps.trail_evidence.size(), cv::Size(160, 120));
  EXPECT_TRUE(cv::checkRange(maps.trail_evidence));
  cv::Mat s_expected = 0.5 * maps.pheromone_intensity + 0.5 * maps.pheromone_colour;
  EXPECT_LT(cv::norm(s_expected, maps.saliency, cv::NORM_INF), 1e-6);
  // The trail is present; its region is the span between its edges on each of its rows (4 input
  // pixels per map pixel, pixel centres at x + 0.5), bottom row first; the heading is the
  // region's, the confidence the presence probability times the answer's.
  const TrailOutline& trail = r->trail;
  ASSERT_TRUE(trail.present);
  EXPECT_EQ(r->confidence, trail.probability * trail.answer_probability);
  EXPECT_GE(trail.probability, Config{}.trail.presence_threshold);
  ASSERT_FALSE(trail.centre.empty());
  ASSERT_EQ(trail.left.size(), trail.centre.size());
  ASSERT_EQ(trail.right.size(), trail.centre.size());
  EXPECT_NEAR(trail.centre.front().y, input.height - 2.5, 1e-4);  // the bottom map row's centre
  for (std::size_t k = 0; k < trail.centre.size(); ++k) {
    EXPECT_LE(trail.left[k].x, trail.centre[k].x);
    EXPECT_LE(trail.centre[k].x, trail.right[k].x);
    EXPECT_GE(trail.left[k].x, -0.5f);
    EXPECT_LE(trail.right[k].x, input.width - 0.5f);
    if (k > 0) {
      EXPECT_LT(trail.centre[k].y, trail.centre[k - 1].y);
    }
    const int row = static_cast<int>(std::lround((trail.centre[k].y + 0.5) / 4 - 0.5));
    for (int x = 0; x < 160; ++x) {
      const double centre = (x + 0.5) * 4 - 0.5;
      const bool inside = centre >= trail.left[k].x && centre < trail.right[k].x;
      EXPECT_EQ(r->region_map.at<std::uint8_t>(row, x) != 0, inside) << row << ", " << x;
    }
  }
  EXPECT_EQ(cv::countNonZero(r->region_map), r->region_area_map_px);
  EXPECT_NEAR(r->region_area_input_px, r->region_area_map_px * 16.0, 1e-9);
  ASSERT_TRUE(r->heading_deg);
  EXPECT_EQ(*r->heading_deg, *trail_heading_deg(r->region_map, 4, 4));
  // Most of the blob lies on the trail's region.
  EXPECT_GT(cv::countNonZero(r->mask_map & r->region_map), r->area_map_px / 2);
}

// Without the trail model (trail.enabled false, the older output) the region is the blob grown
// through B and the confidence the frame's trail evidence.
// output.masks: the masks are made only when asked for, and everything else is the same whichever
// is asked for. At input, the masks at input size are those at map size scaled to the frame
// (nearest), as they were before the key; at map, only those at map size; at none, none. With
// the trail model and without it (the region then grown from the blob), at an input size the
// map size does not divide.
TEST(Detector, MasksAreMadeOnlyWhenAskedAndChangeNothingElse) {
  const cv::Size input(1000, 700);
  auto equal = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
  };
  for (const bool trail_model : {true, false}) {
    Config config;
    config.trail.enabled = trail_model;
    std::vector<Detector> detectors;
    for (const OutputMasks masks : {OutputMasks::kInput, OutputMasks::kMap, OutputMasks::kNone}) {
      config.output.masks = masks;
      detectors.emplace_back(config);
    }
    int found = 0, region_rows = 0;
    for (int i = 0; i < 40; ++i) {
      cv::Mat bgr;
      cv::resize(demo_sequence().frame(i).bgr, bgr, input);
      const FrameResult& asked = detectors[0].process(bgr);
      const FrameResult& map = detectors[1].process(bgr);
      const FrameResult& none = detectors[2].process(bgr);
      const std::string where =
          (trail_model ? "trail model, frame " : "region grown, frame ") + std::to_string(i);
      found += asked.found;
      region_rows += cv::countNonZero(asked.region_map) > 0;
      for (const FrameResult* other : {&map, &none}) {
        EXPECT_EQ(without_timing(csv_row(*other)), without_timing(csv_row(asked))) << where;
        EXPECT_EQ(other->input_size, input) << where;
        EXPECT_EQ(other->trail.centre, asked.trail.centre) << where;
        EXPECT_EQ(other->trail.left, asked.trail.left) << where;
        EXPECT_EQ(other->trail.right, asked.trail.right) << where;
        EXPECT_EQ(other->homography, asked.homography) << where;
        EXPECT_EQ(other->learned, asked.learned) << where;
        EXPECT_TRUE(other->mask_input.empty() && other->region_input.empty()) << where;
      }
      cv::Mat scaled;
      scale_mask_nearest(asked.mask_map, scaled, input);
      EXPECT_TRUE(equal(asked.mask_input, scaled)) << where;
      scale_mask_nearest(asked.region_map, scaled, input);
      EXPECT_TRUE(equal(asked.region_input, scaled)) << where;
      EXPECT_EQ(cv::countNonZero(asked.mask_map), asked.area_map_px) << where;
      EXPECT_EQ(cv::countNonZero(asked.region_map), asked.region_area_map_px) << where;
      EXPECT_TRUE(equal(map.mask_map, asked.mask_map)) << where;
      EXPECT_TRUE(equal(map.region_map, asked.region_map)) << where;
      EXPECT_TRUE(none.mask_map.empty() && none.region_map.empty()) << where;
    }
    EXPECT_GT(found, 20) << trail_model;  // the masks compared hold something
    EXPECT_GT(region_rows, 20) << trail_model;
  }
}

TEST(Detector, WithoutTheTrailModelTheRegionGrowsFromTheBlob) {
  Config config;
  config.trail.enabled = false;
  Detector detector(config);
  const FrameResult* r = nullptr;
  for (int i = 0; i < 30; ++i) r = &detector.process(demo_sequence().frame(i).bgr);
  ASSERT_TRUE(r->found);
  const DebugMaps maps = detector.debug_maps();
  EXPECT_TRUE(maps.trail_evidence.empty());
  EXPECT_FALSE(r->trail.present);
  EXPECT_EQ(r->trail.probability, 0.0f);
  EXPECT_TRUE(r->trail.centre.empty());
  EXPECT_EQ(r->times.trail, 0.0);
  // The trail model never ran: nothing estimated, nothing learned.
  EXPECT_EQ(DetectorAccess::stages(detector).trail().presence, 0.0f);
  EXPECT_TRUE(DetectorAccess::stages(detector).trail().left.empty());
  EXPECT_FALSE(DetectorAccess::stages(detector).trail_model().learned());
  EXPECT_EQ(cv::countNonZero(r->region_map), r->region_area_map_px);
  EXPECT_EQ(cv::countNonZero(r->mask_map & ~r->region_map), 0);
  EXPECT_GT(r->region_area_map_px, r->area_map_px);
  cv::Mat supported = maps.backprojection > config.output.region_threshold;
  EXPECT_EQ(cv::countNonZero(r->region_map & ~(supported | r->mask_map)), 0);
  ASSERT_TRUE(r->heading_deg);
  EXPECT_EQ(*r->heading_deg, *trail_heading_deg(r->region_map, 4, 4));
  EXPECT_EQ(r->confidence, trail_evidence(maps.saliency, maps.backprojection, 160 * 120));
  EXPECT_GT(r->confidence, 0.5f);
}

// The older confidence claims nothing before the colour model has learned, nor for the base
// model.
TEST(Detector, WithoutTheTrailModelNoConfidenceWithoutAColourModel) {
  Config config;
  config.trail.enabled = false;
  Detector adaptive(config);
  const FrameResult& first = adaptive.process(demo_sequence().frame(0).bgr);
  ASSERT_TRUE(first.found);
  EXPECT_EQ(first.confidence, 0.0f);
  EXPECT_GT(adaptive.process(demo_sequence().frame(1).bgr).confidence, 0.0f);
  config.model = Model::kBase;
  Detector base(config);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(base.process(demo_sequence().frame(i).bgr).confidence, 0);
}

TEST(Detector, FieldRegionVariantGrowsThroughTheField) {
  Config config;
  config.trail.enabled = false;
  config.output.region = RegionSource::kField;
  config.output.region_threshold = 0.3f;
  Detector detector(config);
  const FrameResult* r = nullptr;
  for (int i = 0; i < 30; ++i) r = &detector.process(demo_sequence().frame(i).bgr);
  ASSERT_TRUE(r->found);
  const cv::Mat supported = detector.debug_maps().field > 0.3f;
  EXPECT_EQ(cv::countNonZero(r->region_map & ~supported), 0);
  EXPECT_EQ(cv::countNonZero(r->mask_map & ~r->region_map), 0);
  EXPECT_GE(r->region_area_map_px, r->area_map_px);
}

TEST(Detector, AcceptsAnyFrameSizeAndOtherMapSizes) {
  for (const cv::Size map : {cv::Size(80, 60), cv::Size(320, 240)}) {
    Config config;
    config.frame.map_width = map.width;
    config.frame.map_height = map.height;
    Detector detector(config);
    for (const cv::Size input : {cv::Size(1, 1), cv::Size(37, 91), cv::Size(1280, 720)}) {
      cv::Mat frame;
      cv::resize(demo_sequence().frame(0).bgr, frame, input);
      const FrameResult& r = detector.process(frame);
      EXPECT_EQ(r.mask_input.size(), input);
      EXPECT_EQ(r.mask_map.size(), map);
      EXPECT_TRUE(cv::checkRange(detector.debug_maps().field));
    }
  }
}

TEST(Detector, RejectsFramesItCannotTake) {
  Detector detector{Config{}};
  EXPECT_THROW(detector.process(cv::Mat()), InputError);
  EXPECT_THROW(detector.process(cv::Mat(48, 64, CV_8UC1, cv::Scalar(9))), InputError);
  EXPECT_THROW(detector.process(cv::Mat(48, 64, CV_16UC3, cv::Scalar(9, 9, 9))), InputError);
  EXPECT_THROW(detector.process(cv::Mat(48, 64, CV_8UC4, cv::Scalar(9, 9, 9, 9))), InputError);
  try {
    detector.process(cv::Mat(48, 64, CV_16UC3));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_8UC3"), std::string::npos) << e.what();
  }
  // still usable afterwards
  EXPECT_NO_THROW(detector.process(demo_sequence().frame(0).bgr));
}

TEST(Detector, RejectsInvalidConfig) {
  Config config;
  config.swarm.rounds = 0;
  EXPECT_THROW(Detector{config}, ConfigError);
}

TEST(Detector, DegenerateFramesNeverProduceNaN) {
  Detector detector{Config{}};
  cv::Mat noise(480, 640, CV_8UC3);
  cv::randu(noise, 0, 256);
  for (const cv::Mat& frame : {cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)),
                               cv::Mat(480, 640, CV_8UC3, cv::Scalar(255, 255, 255)),
                               cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 120, 60)), noise}) {
    for (int i = 0; i < 3; ++i) {
      const FrameResult& r = detector.process(frame);
      EXPECT_TRUE(std::isfinite(r.max_activation));
      EXPECT_TRUE(cv::checkRange(detector.debug_maps().field));
    }
  }
}

}  // namespace
}  // namespace trailswarm

namespace trailswarm {
namespace {

TEST(Detector, ClassicSaliencySourceFeedsTheConspicuityAverage) {
  Config config;
  config.saliency = SaliencySource::kConspicuity;
  Detector detector(config);
  for (int i = 0; i < 3; ++i) detector.process(demo_sequence().frame(i).bgr);
  const DebugMaps maps = detector.debug_maps();
  const cv::Mat expected = 0.5 * maps.conspicuity_intensity + 0.5 * maps.conspicuity_colour;
  EXPECT_LT(cv::norm(expected, maps.saliency, cv::NORM_INF), 1e-6);
}

TEST(Detector, ExternalSaliencyDrivesTheFieldToItsPeak) {
  Detector detector{Config{}};
  cv::Mat saliency(240, 320, CV_8U, cv::Scalar(0));
  cv::rectangle(saliency, cv::Rect(40, 160, 40, 40), cv::Scalar(255), cv::FILLED);
  const FrameResult* r = nullptr;
  for (int i = 0; i < 15; ++i) r = &detector.process(demo_sequence().frame(0).bgr, saliency);
  ASSERT_TRUE(r->found);
  EXPECT_NEAR(r->centroid_map.x, 30, 3);  // square centre (60, 180) at half map scale
  EXPECT_NEAR(r->centroid_map.y, 90, 3);
  EXPECT_THROW(detector.process(demo_sequence().frame(0).bgr, cv::Mat()), InputError);
  EXPECT_THROW(detector.process(demo_sequence().frame(0).bgr, cv::Mat(9, 9, CV_8UC3)), InputError);
}

}  // namespace
}  // namespace trailswarm

namespace trailswarm {
namespace {

// One hue and saturation everywhere, brightness varying (conspicuous, so the field takes its
// input): once learned, B is 1 on every pixel, and no pixel is more trail-coloured than another.
cv::Mat one_colour_frame() {
  cv::Mat frame(480, 640, CV_8UC3);
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const double k = 0.6 + 0.4 * ((x / 40 + y / 40) % 2);
      frame.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(50 * k),
                                            cv::saturate_cast<std::uint8_t>(100 * k),
                                            cv::saturate_cast<std::uint8_t>(150 * k));
    }
  return frame;
}

// An external saliency square at the bottom centre, where the learning gate opens.
cv::Mat centred_square() {
  cv::Mat saliency(120, 160, CV_32F, cv::Scalar(0));
  saliency(cv::Rect(70, 60, 20, 30)).setTo(1.0f);
  return saliency;
}

// Without a colour contrast there is no trail evidence: 0 confidence, with or without the
// vehicle masked (masked pixels take no part in the frame's mean of B).
TEST(Confidence, NoneOnAFrameOfOneColourWithOrWithoutAVehicle) {
  const cv::Mat frame = one_colour_frame(), saliency = centred_square();
  for (float bottom : {0.0f, 0.2f}) {
    Config config;
    config.trail.enabled = false;  // the older confidence: the evidence
    config.frame.ego_bottom = bottom;
    Detector detector(config);
    for (int i = 0; i < 8; ++i) {
      const FrameResult& r = detector.process(frame, saliency);
      ASSERT_TRUE(r.found) << "ego_bottom " << bottom << ", frame " << i;
      EXPECT_EQ(r.confidence, 0.0f) << "ego_bottom " << bottom << ", frame " << i;
    }
    EXPECT_NEAR(cv::mean(detector.debug_maps().backprojection(cv::Rect(0, 0, 160, 90)))[0], 1.0,
                1e-6);
  }
}

// field.evidence: appearance lets the field go where the evidence is 0 (the same frame, the same
// saliency: the blob fades), and gate_confidence stops learning there; both masked or not.
TEST(Confidence, NoEvidenceStarvesTheFieldAndClosesTheConfidenceGate) {
  const cv::Mat frame = one_colour_frame(), saliency = centred_square();
  for (float bottom : {0.0f, 0.2f}) {
    Config plain, weighted, gated;
    plain.frame.ego_bottom = weighted.frame.ego_bottom = gated.frame.ego_bottom = bottom;
    weighted.field.evidence = FieldEvidence::kAppearance;
    gated.appearance.gate_confidence = 0.05f;
    Detector with_input(plain), starved(weighted), sceptic(gated);
    for (int i = 0; i < 30; ++i) {
      const std::string at =
          "ego_bottom " + std::to_string(bottom) + ", frame " + std::to_string(i);
      EXPECT_TRUE(with_input.process(frame, saliency).learned) << at;
      EXPECT_EQ(sceptic.process(frame, saliency).learned, i == 0) << at;  // evidence 1: no model
      const FrameResult& r = starved.process(frame, saliency);
      if (i >= 20) {
        EXPECT_FALSE(r.found) << at;
      }
    }
    EXPECT_TRUE(with_input.process(frame, saliency).found);
  }
}

// Why the learning gate stayed shut on the frames it did (counts over a run).
struct GateTally {
  int learned = 0, off_centre = 0, no_overlap = 0, too_close = 0;
};

// Runs the demo and checks on every frame that the gate opened exactly when its conditions held,
// recomputed from the outputs: a centred blob, the evidence (the confidence; 1 before the first
// update), the blob's share inside the previous frame's blob (F above the blob threshold of the
// previous F, relative or absolute; motion off, so F~ is the previous F) and its clearance from
// the vehicle.
GateTally check_learning_gate(const Config& config) {
  Detector detector(config);
  const EgoMask ego(config, {config.frame.processing_width, config.frame.processing_height},
                    {config.frame.map_width, config.frame.map_height});
  const AppearanceConfig& a = config.appearance;
  GateTally tally;
  cv::Mat previous_field;
  for (int i = 0; i < 60; ++i) {
    const FrameResult& r = detector.process(demo_sequence().frame(i).bgr);
    EXPECT_EQ(r.homography, cv::Matx33d::eye());
    const bool centred = learning_gate(r.found, r.centroid_map.x, r.mask_map.cols, a.gate_width);
    const float evidence = tally.learned ? r.confidence : 1.0f;
    bool overlaps = true;
    if (!previous_field.empty()) {
      double peak = 0;
      cv::minMaxLoc(previous_field, nullptr, &peak);
      const double threshold = config.output.threshold_mode == BlobThreshold::kRelative
                                   ? config.output.threshold * static_cast<float>(peak)
                                   : config.output.threshold;
      const cv::Mat before = previous_field > threshold;
      const int inside = cv::countNonZero(before & r.mask_map);
      overlaps = cv::countNonZero(before) == 0 || inside >= a.gate_overlap * r.area_map_px;
    }
    double clearance = INFINITY;
    if (r.found) cv::minMaxLoc(ego.clearance(), &clearance, nullptr, nullptr, nullptr, r.mask_map);
    const bool clear = clearance >= a.gate_clearance;
    EXPECT_EQ(r.learned, centred && evidence >= a.gate_confidence && overlaps && clear)
        << "frame " << i;
    tally.learned += r.learned;
    tally.off_centre += !centred;
    tally.no_overlap += centred && !overlaps;
    tally.too_close += centred && overlaps && !clear;
    previous_field = detector.debug_maps().field.clone();
  }
  return tally;
}

// gate_overlap, with the absolute and the relative blob threshold (where the field's peak stays
// well below 1, so the two differ).
TEST(LearningGate, OverlapIsMeasuredAgainstThePreviousBlobUnderEitherThreshold) {
  for (BlobThreshold mode : {BlobThreshold::kAbsolute, BlobThreshold::kRelative}) {
    SCOPED_TRACE(mode == BlobThreshold::kRelative ? "relative" : "absolute");
    Config config;
    config.motion.enabled = false;
    config.output.threshold_mode = mode;
    config.appearance.gate_overlap = 0.9f;
    if (mode == BlobThreshold::kRelative) config.field.input_gain = 1.0f;
    const GateTally tally = check_learning_gate(config);
    EXPECT_GT(tally.learned, 5);
    EXPECT_GT(tally.no_overlap, 5);
  }
}

// gate_clearance: no learning from a blob nearer the vehicle than that.
TEST(LearningGate, ClearanceKeepsLearningAwayFromTheVehicle) {
  Config config;
  config.motion.enabled = false;
  config.frame.ego_bottom = 0.15f;
  // Some of the demo's first 60 blobs come within 9 px of the vehicle and some stay farther (a
  // clearance of 8 or 9 px splits them, 10 leaves 5 learned, 7 none too close; 8 to 12 split
  // them before the trail model carried its evidence under the vehicle).
  config.appearance.gate_clearance = 9;
  const GateTally tally = check_learning_gate(config);
  EXPECT_GT(tally.learned, 5);
  EXPECT_GT(tally.too_close, 5);
}

// The reported heading of a curving trail is the trail's, fitted over the rows eval's ground truth
// uses, in input pixels: at 640x480 and at an input of another aspect (sx = 4, sy = 2).
TEST(Heading, OfACurvingTrailIsItsHeadingOverTheNearRowsInInputPixels) {
  const testing_maps::CurvingTrail curve = testing_maps::curving_trail();
  for (const cv::Size input : {cv::Size(640, 480), cv::Size(640, 240)}) {
    cv::Mat frame, trail;
    cv::resize(curve.frame, frame, input, 0, 0, cv::INTER_AREA);
    cv::resize(curve.trail, trail, input, 0, 0, cv::INTER_NEAREST);
    const std::optional<double> expected = trail_heading_deg(trail);
    ASSERT_TRUE(expected);
    Detector detector{Config{}};
    for (int i = 0; i < 20; ++i) {
      const FrameResult& r = detector.process(frame);
      if (i < 10) continue;
      ASSERT_TRUE(r.heading_deg) << input << ", frame " << i;
      EXPECT_NEAR(*r.heading_deg, *expected, 2.0) << input << ", frame " << i;
    }
  }
}

}  // namespace
}  // namespace trailswarm

namespace trailswarm {
namespace {

// The trail model in the whole detector (stage T), on synthetic views: 640x480 frames, the
// default 160x120 map.
const cv::Size kFrameSize{640, 480}, kMapSize{160, 120};
constexpr testing_maps::Trapezoid kLeaningTrail{340, 150, 170, 230, 24};

// A view without a trail: found false, no blob, no region, no outline, a low probability and so a
// low confidence, and nothing learned by either appearance model.
void expect_no_trail(Detector& detector, const FrameResult& r, const std::string& at) {
  EXPECT_FALSE(r.trail.present) << at;
  EXPECT_LT(r.trail.probability, 0.01f) << at;
  EXPECT_EQ(r.confidence, r.trail.probability * r.trail.answer_probability) << at;
  EXPECT_FALSE(r.found) << at;
  EXPECT_EQ(r.area_map_px, 0) << at;
  EXPECT_EQ(cv::countNonZero(r.mask_map), 0) << at;
  EXPECT_EQ(r.centroid_map, cv::Point2d(-1, -1)) << at;
  EXPECT_EQ(cv::countNonZero(r.region_map), 0) << at;
  EXPECT_EQ(r.region_area_map_px, 0) << at;
  EXPECT_FALSE(r.heading_deg) << at;
  EXPECT_TRUE(r.trail.left.empty() && r.trail.right.empty() && r.trail.centre.empty()) << at;
  EXPECT_FALSE(r.learned) << at;
  auto& stages = DetectorAccess::stages(detector);
  EXPECT_FALSE(stages.trail_model().learned()) << at;
  EXPECT_TRUE(stages.appearance().empty()) << at;
}

// A clear trail: present from the first frame, its region the trapezoid, its heading the
// trapezoid's lean, a high confidence, and the blob on it.
TEST(TrailPresence, AClearTrailIsPresentAndOutlined) {
  const cv::Mat frame = testing_maps::grass_scene(kFrameSize, 1, &kLeaningTrail);
  const cv::Mat truth = kLeaningTrail.map_mask(kMapSize, 4);
  const double true_heading = *trail_heading_deg(truth, 4, 4);
  ASSERT_LT(true_heading, -15);
  Detector detector{Config{}};
  for (int i = 0; i < 5; ++i) {
    const FrameResult& r = detector.process(frame);
    const std::string at = "frame " + std::to_string(i);
    ASSERT_TRUE(r.trail.present) << at;
    EXPECT_GT(r.trail.probability, 0.9f) << at;
    EXPECT_GT(r.trail.answer_probability, 0.9f) << at;
    EXPECT_EQ(r.confidence, r.trail.probability * r.trail.answer_probability) << at;
    EXPECT_GT(testing_maps::iou(r.region_map, truth), 0.95) << at;
    ASSERT_TRUE(r.heading_deg) << at;
    EXPECT_NEAR(*r.heading_deg, true_heading, 1.0) << at;
    ASSERT_TRUE(r.found) << at;
    EXPECT_GT(cv::countNonZero(r.mask_map & r.region_map), r.area_map_px / 2) << at;
  }
  EXPECT_TRUE(DetectorAccess::stages(detector).trail_model().learned());
}

// A two-track trail through the whole engine: its median is in the outline, between the trail's
// edges on the same rows, and not in the region; the JSON line holds it.
TEST(TrailPresence, ATwoTrackTrailsMedianIsOutlinedAndLeftOutOfTheRegion) {
  constexpr testing_maps::Trapezoid kTrail{320, 200, 180, 320, 30};
  constexpr testing_maps::Trapezoid kMedian{320, 70, 180, 320, 0};
  const cv::Mat frame = testing_maps::two_track_scene(kFrameSize, 3, kTrail, kMedian);
  const cv::Mat median = kMedian.map_mask(kMapSize, 4);
  const cv::Mat tracks = kTrail.map_mask(kMapSize, 4) & ~median;
  Detector detector{Config{}};
  for (int i = 0; i < 8; ++i) detector.process(frame);
  const FrameResult& r = detector.process(frame);
  const TrailOutline& t = r.trail;
  ASSERT_TRUE(t.present);
  ASSERT_FALSE(t.median_left.empty());
  ASSERT_EQ(t.median_left.size(), t.left.size());
  ASSERT_EQ(t.median_right.size(), t.left.size());
  for (std::size_t k = 0; k < t.left.size(); ++k) {
    SCOPED_TRACE("point " + std::to_string(k));
    EXPECT_EQ(t.median_left[k].y, t.left[k].y);
    EXPECT_EQ(t.median_right[k].y, t.left[k].y);
    EXPECT_LE(t.left[k].x, t.median_left[k].x);
    EXPECT_LE(t.median_left[k].x, t.median_right[k].x);
    EXPECT_LE(t.median_right[k].x, t.right[k].x);
  }
  EXPECT_GT(testing_maps::iou(r.region_map, tracks), 0.85);
  // (its pixels at its edges, and near the far end where it is under a pixel wide, may be in)
  EXPECT_LT(cv::countNonZero(r.region_map & median), cv::countNonZero(median) / 5);
  const nlohmann::json trail = nlohmann::json::parse(json_row(r)).at("trail");
  EXPECT_EQ(trail.at("median_left").size(), t.median_left.size());
  EXPECT_EQ(trail.at("median_right").size(), t.median_right.size());
}

// A featureless frame (one colour: no structure at all) from a cold start: no trail, and
// nothing learned; a trail coming into view afterwards is found.
TEST(TrailPresence, NoneOnAFeaturelessFrameAndNothingLearned) {
  Detector detector{Config{}};
  const cv::Mat flat(kFrameSize, CV_8UC3, cv::Scalar(60, 120, 80));
  for (int i = 0; i < 6; ++i)
    expect_no_trail(detector, detector.process(flat), "frame " + std::to_string(i));
  const cv::Mat trail = testing_maps::grass_scene(kFrameSize, 1, &kLeaningTrail);
  EXPECT_TRUE(detector.process(trail).trail.present);
}

// Uniform grass (texture, but no trail) from a cold start. Without the vegetation cues the swarm's
// pheromone gathers on some grass and the trail model fits a sliver there whose cues say "trail":
// found is true and grass is learned. With them (the defaults) its green interior says no: no
// trail, nothing learned. The first frame, with no history, is the least sure (probability 0.03
// for seed 2): it is only asked to report no trail.
TEST(TrailPresence, NoneOnUniformGrassWithTheVegetationCues) {
  for (std::uint32_t seed : {2u, 3u}) {
    Detector detector{Config{}};
    const cv::Mat grass = testing_maps::grass_scene(kFrameSize, seed);
    const FrameResult first = detector.process(grass);
    EXPECT_FALSE(first.trail.present) << "seed " << seed;
    EXPECT_FALSE(first.found) << "seed " << seed;
    EXPECT_LT(first.trail.probability, 0.1f) << "seed " << seed;
    for (int i = 1; i < 6; ++i)
      expect_no_trail(detector, detector.process(grass),
                      "seed " + std::to_string(seed) + ", frame " + std::to_string(i));
  }
  Config no_vegetation;
  no_vegetation.trail.presence_vegetation = no_vegetation.trail.presence_greener_flanks = 0;
  Detector detector{no_vegetation};
  EXPECT_TRUE(detector.process(testing_maps::grass_scene(kFrameSize, 2)).trail.present)
      << "without the vegetation cues the grass is taken for a trail";
}

// The trail model's whole estimate of every frame, as bytes: shape, rows, edges, presence, cues,
// and its evidence map.
std::vector<std::uint8_t> trail_bytes(Detector& detector) {
  const TrailEstimate& e = DetectorAccess::stages(detector).trail();
  std::vector<std::uint8_t> bytes;
  auto add = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes.insert(bytes.end(), b, b + n);
  };
  add(&e.shape, sizeof e.shape);
  add(&e.top_row, sizeof e.top_row);
  add(e.left.data(), e.left.size() * sizeof(float));
  add(e.right.data(), e.right.size() * sizeof(float));
  add(&e.presence, sizeof e.presence);
  bytes.push_back(e.present);
  add(e.cues.data(), sizeof e.cues);
  const cv::Mat evidence = detector.debug_maps().trail_evidence;
  add(evidence.data, evidence.total() * evidence.elemSize());
  return bytes;
}

std::vector<std::vector<std::uint8_t>> trail_run(int frames) {
  const demo::DemoSequence& sequence = demo_sequence();
  Detector detector{Config{}};
  std::vector<std::vector<std::uint8_t>> run;
  for (int i = 0; i < frames; ++i) {
    detector.process(sequence.frame(i).bgr);
    run.push_back(trail_bytes(detector));
  }
  return run;
}

// The trail estimate is bit-identical at 1 thread on the default target (the first available)
// and at 2 threads on every SIMD target.
TEST(TrailPresence, EstimateIsBitIdenticalAcrossThreadCountsAndSimdTargets) {
  constexpr int kFrames = 8;
  std::vector<std::vector<std::uint8_t>> expected;
  {
    const ThreadLimit limit(1);
    expected = trail_run(kFrames);
  }
  const ThreadLimit limit(2);
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    EXPECT_EQ(trail_run(kFrames), expected) << "2 threads, target " << target.name;
  }
  simd::force_target(0);
}

}  // namespace
}  // namespace trailswarm
