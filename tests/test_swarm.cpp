// The production swarm against the plain reference, and the swarm's schedules.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "kernels/receptive_field.hpp"
#include "kernels/simd.hpp"
#include "kernels/walk_kernels.hpp"
#include "pipeline/reference_swarm.hpp"
#include "pipeline/swarm.hpp"
#include "tests/test_maps.hpp"

namespace trailswarm {
namespace {

struct SwarmCase {
  Config config;
  cv::Mat ci, cc, b;
  std::array<cv::Mat, 2> start;  // lambda F~
};

SwarmCase make_case(std::uint32_t seed, Model model) {
  SwarmCase c;
  c.config.model = model;
  const int w = c.config.frame.map_width, h = c.config.frame.map_height;
  c.ci = testing_maps::trail_like(w, h, seed, 0.45);
  c.cc = testing_maps::trail_like(w, h, seed + 1, 0.55);
  c.b = testing_maps::noise(w, h, seed + 2);
  const cv::Mat f = testing_maps::noise(w, h, seed + 3) * 0.1;
  c.start = {f.clone(), f.clone()};
  return c;
}

void run_both(const SwarmCase& c, std::uint32_t frame, std::array<cv::Mat, 2>& production,
              std::array<cv::Mat, 2>& reference, const int* bottom = nullptr) {
  const SwarmFrame in{{view(c.ci), view(c.cc)}, view(c.b), frame, bottom};
  production = {c.start[0].clone(), c.start[1].clone()};
  reference = {c.start[0].clone(), c.start[1].clone()};
  Swarm swarm(c.config, c.ci.cols, c.ci.rows);
  swarm.run(in, {span(production[0]), span(production[1])});
  reference_swarm(c.config, in, {span(reference[0]), span(reference[1])});
}

void expect_batch_one_matches_reference(const std::function<void(Config&)>& adjust) {
  for (Model model : {Model::kAdaptive, Model::kBase}) {
    for (std::uint32_t frame : {0u, 7u, 250u}) {
      SwarmCase c = make_case(11 + frame, model);
      adjust(c.config);
      std::array<cv::Mat, 2> production, reference;
      run_both(c, frame, production, reference);
      for (int m = 0; m < 2; ++m) {
        EXPECT_EQ(testing_maps::count_different_bits(production[m], reference[m]), 0)
            << "feature " << m << " frame " << frame << " target " << simd::active_target().name;
        EXPECT_GT(cv::norm(production[m], c.start[m], cv::NORM_L1), 1.0)
            << "swarm deposited nothing";
      }
    }
  }
}

// On every SIMD target, since the walk is a Highway kernel.
TEST(Swarm, BatchOneIsBitIdenticalToReference) {
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    expect_batch_one_matches_reference([](Config&) {});
  }
  simd::force_target(0);
}

// A wider field step, and centre scans shorter than a vector (the scalar path) and longer than
// two (several vectors, the last one overlapping).
TEST(Swarm, BatchOneIsBitIdenticalToReferenceForOtherGeometries) {
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    for (const int scan : {3, 41})
      expect_batch_one_matches_reference([scan](Config& config) {
        config.swarm.field_step = 2;
        config.swarm.centre_max_scan = scan;
      });
  }
  simd::force_target(0);
}

// The appearance behaviour, the contrast and appearance boundaries (B read in the walk) and the
// trail-hypothesis deposit, at field steps 1 (row segments) and 2, with scans on both sides of a
// vector's length.
TEST(Swarm, BatchOneIsBitIdenticalToReferenceWithTheAppearanceBehaviourAndBoundaries) {
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    for (const CentreBoundary boundary : {CentreBoundary::kContrast, CentreBoundary::kAppearance})
      for (const int step : {1, 2})
        expect_batch_one_matches_reference([&](Config& config) {
          config.swarm.alpha_appearance = 2.5f;
          config.swarm.centre_boundary = boundary;
          config.swarm.field_step = step;
          config.swarm.centre_max_scan = step == 1 ? 41 : 5;
          config.swarm.iterations = 60;
          config.swarm.deposit = step == 1 ? DepositSpan::kHypothesis : DepositSpan::kPath;
        });
  }
  simd::force_target(0);
}

// An ego vehicle: p-ants start above its top edge, which varies by column, and never in a column
// it fills (here half of the first frame's creation band); batch 1 still equals the reference.
TEST(Swarm, BatchOneIsBitIdenticalToReferenceAboveAnEgoVehicle) {
  for (const simd::Target& target : simd::available_targets()) {
    simd::force_target(target.bits);
    for (std::uint32_t frame : {0u, 40u}) {
      SwarmCase c = make_case(5 + frame, Model::kAdaptive);
      const int w = c.ci.cols, h = c.ci.rows;
      std::vector<int> bottom(w);
      for (int k = 0; k < w; ++k) bottom[k] = h - 1 - 12 - std::abs(k - w / 2) / 5;
      for (int k = w / 2 - 4; k < w / 2 + 4; ++k) bottom[k] = -1;
      std::array<cv::Mat, 2> production, reference;
      run_both(c, frame, production, reference, bottom.data());
      for (int m = 0; m < 2; ++m) {
        EXPECT_EQ(testing_maps::count_different_bits(production[m], reference[m]), 0)
            << "feature " << m << " frame " << frame << " target " << simd::active_target().name;
        EXPECT_GT(cv::norm(production[m], c.start[m], cv::NORM_L1), 1.0);
        // Nothing below the lowest bottom: p-ants start above it and never move down.
        const int lowest = *std::max_element(bottom.begin(), bottom.end());
        EXPECT_EQ(cv::norm(production[m].rowRange(lowest + 1, h),
                           c.start[m].rowRange(lowest + 1, h), cv::NORM_INF),
                  0.0);
      }
    }
  }
  simd::force_target(0);
}

// Utilities drowned in noise and no commit: walks turn back often, so paths revisit pixels and
// the deposit's de-duplication is exercised.
TEST(Swarm, BatchOneIsBitIdenticalToReferenceForWanderingWalks) {
  expect_batch_one_matches_reference([](Config& config) {
    config.swarm.alpha_commit = 0;
    config.swarm.gamma0 = 50;
    config.swarm.gamma_decay = 1;
  });
}

// A path's distinct pixels in first-visit order, the plain way.
std::vector<kernels::PathPixel> distinct_by_search(const std::vector<kernels::PathPixel>& path) {
  std::vector<kernels::PathPixel> distinct;
  for (const kernels::PathPixel& p : path)
    if (std::none_of(distinct.begin(), distinct.end(),
                     [&](const kernels::PathPixel& q) { return q.x == p.x && q.y == p.y; }))
      distinct.push_back(p);
  return distinct;
}

TEST(CompactDistinct, DropsRevisitsKeepingFirstVisitOrder) {
  // Right, back left (a revisit), up, left, right twice (two revisits), up-left.
  std::vector<kernels::PathPixel> path = {{5, 5}, {6, 5}, {5, 5}, {5, 4}, {4, 4},
                                          {5, 4}, {6, 4}, {5, 4}, {4, 3}};
  const int n = kernels::compact_distinct(path.data(), static_cast<int>(path.size()));
  const std::vector<kernels::PathPixel> expected = {{5, 5, 5, 5}, {6, 5, 6, 6}, {5, 4, 5, 5},
                                                    {4, 4, 4, 4}, {6, 4, 6, 6}, {4, 3, 4, 4}};
  ASSERT_EQ(n, static_cast<int>(expected.size()));
  for (int i = 0; i < n; ++i)
    EXPECT_TRUE(path[i].x == expected[i].x && path[i].y == expected[i].y) << "pixel " << i;
}

TEST(CompactDistinct, AgreesWithSearchOnRandomWalks) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<kernels::PathPixel> path = {{50, 50, 50, 50}};
    const int steps = static_cast<int>(random() % 40);
    for (int i = 0; i < steps; ++i) {
      // Mostly sideways, so rows hold long runs with many revisits.
      const int action = random() % 4 ? (random() % 2 ? 0 : 4) : static_cast<int>(random() % 5);
      const kernels::Offset move = kernels::kMove[action];
      const int x = path.back().x + move.dx;
      path.push_back({x, path.back().y + move.dy, x, x});
    }
    const std::vector<kernels::PathPixel> expected = distinct_by_search(path);
    const int n = kernels::compact_distinct(path.data(), static_cast<int>(path.size()));
    ASSERT_EQ(n, static_cast<int>(expected.size())) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      ASSERT_TRUE(path[i].x == expected[i].x && path[i].y == expected[i].y)
          << "trial " << trial << " pixel " << i;
  }
}

// Each row's spans, scanned from x0 to x1 in path order, skipping pixels seen before.
TEST(HypothesisPixels, AgreesWithAScanOfEverySpanOnRandomWalks) {
  std::mt19937 random(11);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<kernels::PathPixel> path = {{50, 50, 50, 50}};
    const int steps = static_cast<int>(random() % 40);
    for (int i = 0; i <= steps; ++i) {
      kernels::PathPixel& here = path.back();
      here.x0 = here.x - static_cast<int>(random() % 6);  // each span holds its pixel
      here.x1 = here.x + static_cast<int>(random() % 6);
      if (i == steps) break;
      const int action = random() % 4 ? (random() % 2 ? 0 : 4) : static_cast<int>(random() % 5);
      const kernels::Offset move = kernels::kMove[action];
      path.push_back({here.x + move.dx, here.y + move.dy, 0, 0});
      path.back().x0 = path.back().x1 = path.back().x;
    }
    std::vector<kernels::PathPixel> expected;
    for (const kernels::PathPixel& p : path)
      for (int x = p.x0; x <= p.x1; ++x)
        if (std::none_of(expected.begin(), expected.end(),
                         [&](const kernels::PathPixel& q) { return q.x == x && q.y == p.y; }))
          expected.push_back({x, p.y, x, x});
    std::vector<kernels::PathPixel> out(path.size() * 11);
    const int n =
        kernels::hypothesis_pixels(path.data(), static_cast<int>(path.size()), out.data());
    ASSERT_EQ(n, static_cast<int>(expected.size())) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      ASSERT_TRUE(out[i].x == expected[i].x && out[i].y == expected[i].y)
          << "trial " << trial << " pixel " << i;
  }
}

TEST(Swarm, PheromoneStaysInUnitInterval) {
  SwarmCase c = make_case(3, Model::kAdaptive);
  c.config.swarm.epsilon0 = 0.2f;  // saturate on purpose
  std::array<cv::Mat, 2> production, reference;
  run_both(c, 1, production, reference);
  for (const cv::Mat& p : production) {
    double lo, hi;
    cv::minMaxLoc(p, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    EXPECT_EQ(hi, 1.0);
  }
}

TEST(Swarm, SameSeedSameResultDifferentSeedDifferentResult) {
  SwarmCase c = make_case(5, Model::kAdaptive);
  std::array<cv::Mat, 2> a, b, unused;
  run_both(c, 2, a, unused);
  run_both(c, 2, b, unused);
  EXPECT_EQ(testing_maps::count_different_bits(a[0], b[0]), 0);
  c.config.seed = 99;
  run_both(c, 2, b, unused);
  EXPECT_GT(testing_maps::count_different_bits(a[0], b[0]), 0);
}

TEST(Swarm, LargerBatchesStillDepositComparableTotals) {
  SwarmCase c = make_case(8, Model::kBase);
  std::array<cv::Mat, 2> one, unused;
  run_both(c, 3, one, unused);
  c.config.swarm.batch_size = 8;
  std::array<cv::Mat, 2> eight;
  run_both(c, 3, eight, unused);
  const double total_one = cv::sum(one[0])[0], total_eight = cv::sum(eight[0])[0];
  EXPECT_NEAR(total_eight / total_one, 1.0, 0.2);
}

TEST(SwarmPlan, RhoGrowsLinearlyFromRho0ToFinal) {
  Config config;
  const SwarmPlan plan(config, 160, 120);
  EXPECT_FLOAT_EQ(plan.rho(0), 0.1f);
  EXPECT_NEAR(plan.rho(2 * config.swarm.rounds - 1), 0.9f, 1e-5);
  EXPECT_NEAR(plan.rho(100) - plan.rho(99), plan.rho(1) - plan.rho(0), 1e-6);
}

TEST(SwarmPlan, BootstrapBandGrowsHalfAPercentPerFrameUntilFullWidth) {
  Config config;
  const SwarmPlan plan(config, 200, 120);
  EXPECT_EQ(plan.band(200, SwarmFrame{.frame_index = 0}).width, 20);   // 10% of w
  EXPECT_EQ(plan.band(200, SwarmFrame{.frame_index = 0}).first, 90);   // centred
  EXPECT_EQ(plan.band(200, SwarmFrame{.frame_index = 10}).width, 30);  // +0.5% of w per frame
  EXPECT_EQ(plan.band(200, SwarmFrame{.frame_index = 180}).width, 200);
  EXPECT_EQ(plan.band(200, SwarmFrame{.frame_index = 1000}).width, 200);
  config.model = Model::kBase;
  const SwarmPlan base(config, 200, 120);
  EXPECT_EQ(base.band(200, SwarmFrame{.frame_index = 0}).width, 200);
  EXPECT_EQ(base.band(200, SwarmFrame{.frame_index = 0}).first, 0);
}

}  // namespace
}  // namespace trailswarm
