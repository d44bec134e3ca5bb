// Philox4x32-10 against the Random123 known-answer vectors, and the per-p-ant streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "kernels/philox.hpp"
#include "kernels/simd.hpp"

namespace trailswarm {
namespace {

// Random123 kat_vectors, "philox4x32 10" lines: counter, key -> output.
TEST(Philox4x32, ZeroCounterZeroKey) {
  const Philox4x32Block out = philox4x32({0u, 0u}, {0u, 0u, 0u, 0u});
  const Philox4x32Block expected = {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u};
  EXPECT_EQ(out, expected);
}

TEST(Philox4x32, AllOnes) {
  const Philox4x32Block out =
      philox4x32({0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu});
  const Philox4x32Block expected = {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu};
  EXPECT_EQ(out, expected);
}

TEST(Philox4x32, PiDigits) {
  const Philox4x32Block out =
      philox4x32({0xa4093822u, 0x299f31d0u}, {0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u});
  const Philox4x32Block expected = {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u};
  EXPECT_EQ(out, expected);
}

std::vector<std::uint32_t> draws(RngStream stream, int n) {
  std::vector<std::uint32_t> v(n);
  for (auto& x : v) x = stream.next_u32();
  return v;
}

TEST(RngStream, SameKeyGivesTheSameSequence) {
  const auto a = draws(RngStream(42, 7, Feature::kColour, 13), 64);
  const auto b = draws(RngStream(42, 7, Feature::kColour, 13), 64);
  EXPECT_EQ(a, b);
  // The sequence is not stuck: a block of four is followed by a different block.
  EXPECT_NE(std::vector<std::uint32_t>(a.begin(), a.begin() + 4),
            std::vector<std::uint32_t>(a.begin() + 4, a.begin() + 8));
}

TEST(RngStream, AnyKeyComponentChangesTheSequence) {
  const auto base = draws(RngStream(42, 7, Feature::kIntensity, 13), 16);
  EXPECT_NE(base, draws(RngStream(43, 7, Feature::kIntensity, 13), 16)) << "seed";
  EXPECT_NE(base, draws(RngStream(42ull | (1ull << 32), 7, Feature::kIntensity, 13), 16))
      << "seed, high 32 bits";
  EXPECT_NE(base, draws(RngStream(42, 8, Feature::kIntensity, 13), 16)) << "frame";
  EXPECT_NE(base, draws(RngStream(42, 7, Feature::kColour, 13), 16)) << "feature";
  EXPECT_NE(base, draws(RngStream(42, 7, Feature::kIntensity, 14), 16)) << "ant";
  // Streams of neighbouring ants share no leading value.
  const auto other = draws(RngStream(42, 7, Feature::kIntensity, 14), 16);
  for (std::uint32_t v : base)
    for (std::uint32_t w : other) EXPECT_NE(v, w);
}

TEST(RngStream, UniformIsInUnitIntervalWithMeanOneHalf) {
  RngStream rng(1, 0, Feature::kIntensity, 0);
  double sum = 0;
  float lo = 1, hi = 0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) {
    const float u = rng.uniform();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.01);
  EXPECT_LT(lo, 0.001f);
  EXPECT_GT(hi, 0.999f);
}

TEST(RngStream, BelowIsInRangeAndRoughlyUniform) {
  for (int n : {1, 2, 7, 10, 120}) {
    RngStream rng(5, 3, Feature::kColour, static_cast<std::uint32_t>(n));
    constexpr int kDraws = 100000;
    std::vector<int> counts(n, 0);
    for (int i = 0; i < kDraws; ++i) {
      const int k = rng.below(n);
      ASSERT_GE(k, 0);
      ASSERT_LT(k, n);
      ++counts[k];
    }
    if (n == 1) continue;
    const double expected = static_cast<double>(kDraws) / n;
    double chi2 = 0;
    for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
    // n-1 degrees of freedom: mean n-1, sd sqrt(2(n-1)); allow a wide margin.
    const double dof = n - 1;
    EXPECT_LT(chi2, dof + 6 * std::sqrt(2 * dof) + 10) << "n = " << n;
    for (int k = 0; k < n; ++k) EXPECT_GT(counts[k], 0) << "n = " << n << " value " << k;
  }
}

// The SIMD Philox kernel, on every compiled target, against the scalar philox4x32: odd counts
// exercise the single-block tail, and the block counter wraps past 2^32 - 1.
TEST(PhiloxBlocks, EqualScalarBlocksOnEveryTarget) {
  const StreamKey stream(0x123456789abcdefull, 77, Feature::kColour, 42);
  const auto targets = simd::available_targets();
  ASSERT_GE(targets.size(), 2u);
  for (const simd::Target& target : targets) {
    simd::force_target(target.bits);
    for (const std::uint32_t first : {0u, 5u, 0xfffffff0u})
      for (const int count : {1, 3, 16, 37}) {
        std::vector<std::uint32_t> words(4 * count);
        kernels::philox_blocks(stream, first, count, words.data());
        for (int i = 0; i < count; ++i) {
          const auto block = philox4x32(stream.key, stream.counter(first + i));
          for (int j = 0; j < 4; ++j)
            ASSERT_EQ(words[4 * i + j], block[j])
                << target.name << " first " << first << " block " << i << " word " << j;
        }
      }
  }
  simd::force_target(0);
}

TEST(BufferedRngStream, YieldsTheDrawsOfRngStream) {
  RngStream plain(9, 4, Feature::kIntensity, 3);
  kernels::BufferedRngStream buffered(9, 4, Feature::kIntensity, 3);
  for (int i = 0; i < 1000; ++i) {  // several refills; mixed draw kinds
    if (i % 3 == 0)
      ASSERT_EQ(buffered.below(5), plain.below(5)) << i;
    else if (i % 3 == 1)
      ASSERT_EQ(buffered.uniform(), plain.uniform()) << i;
    else
      ASSERT_EQ(buffered.next_u32(), plain.next_u32()) << i;
  }
}

// take(n) hands out the next n draws in one run, also when they straddle a refill (a stream of
// 128-word refills read 5, 8 or 1 at a time), and restart() begins another p-ant's stream.
TEST(BufferedRngStream, TakeAndRestartKeepTheSequence) {
  kernels::BufferedRngStream buffered(1, 2, Feature::kColour, 3);
  for (const std::uint32_t ant : {3u, 4u}) {
    if (ant != 3) buffered.restart(StreamKey(1, 2, Feature::kColour, ant));
    RngStream plain(1, 2, Feature::kColour, ant);
    for (int i = 0; i < 300; ++i) {
      const int n = i % 3 == 0 ? 5 : i % 3 == 1 ? 8 : 1;
      const std::uint32_t* draws = buffered.take(n);
      for (int k = 0; k < n; ++k)
        ASSERT_EQ(draws[k], plain.next_u32()) << "ant " << ant << ", take " << i;
    }
  }
}

}  // namespace
}  // namespace trailswarm
