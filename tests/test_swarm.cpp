// The production swarm against the plain reference, and the swarm's schedules.
#include <gtest/gtest.h>

#include <functional>

#include "kernels/simd.hpp"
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
              std::array<cv::Mat, 2>& reference) {
  const SwarmFrame in{{view(c.ci), view(c.cc)}, view(c.b), frame};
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
  EXPECT_EQ(plan.band(200, 0).width, 20);   // 10% of w
  EXPECT_EQ(plan.band(200, 0).first, 90);   // centred
  EXPECT_EQ(plan.band(200, 10).width, 30);  // +0.5% of w per frame
  EXPECT_EQ(plan.band(200, 180).width, 200);
  EXPECT_EQ(plan.band(200, 1000).width, 200);
  config.model = Model::kBase;
  const SwarmPlan base(config, 200, 120);
  EXPECT_EQ(base.band(200, 0).width, 200);
  EXPECT_EQ(base.band(200, 0).first, 0);
}

}  // namespace
}  // namespace trailswarm
