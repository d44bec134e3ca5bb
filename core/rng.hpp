// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11). Every p-ant owns a stream
// keyed by (seed, frame index, feature, p-ant index), so its draws do not depend on how many
// threads run or on the order in which p-ants are scheduled.
#pragma once

#include <array>
#include <cstdint>

namespace trailswarm {

using Philox4x32Block = std::array<std::uint32_t, 4>;

// Philox4x32's round multipliers and key increments (shared with kernels/philox.cpp).
inline constexpr std::uint32_t kPhiloxMul0 = 0xD2511F53u, kPhiloxMul1 = 0xCD9E8D57u;
inline constexpr std::uint32_t kPhiloxWeyl0 = 0x9E3779B9u, kPhiloxWeyl1 = 0xBB67AE85u;

// One Philox4x32-10 block for (key, counter).
inline Philox4x32Block philox4x32(std::array<std::uint32_t, 2> key, Philox4x32Block ctr) {
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxMul0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxMul1) * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    key[0] += kPhiloxWeyl0;
    key[1] += kPhiloxWeyl1;
  }
  return ctr;
}

// Which map a p-ant lives on; also the feature index of its RNG stream.
enum class Feature : std::uint32_t { kIntensity = 0, kColour = 1 };

// The key and counter words of a p-ant's stream: block b of stream (key, id, frame) is
// philox4x32(key, {b, id, frame, kStreamTag}).
struct StreamKey {
  StreamKey(std::uint64_t seed, std::uint32_t frame, Feature feature, std::uint32_t ant)
      : key{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)},
        id((static_cast<std::uint32_t>(feature) << 31) ^ ant),
        frame(frame) {}
  static constexpr std::uint32_t kStreamTag = 0x7261696cu;
  std::array<std::uint32_t, 2> key;
  std::uint32_t id, frame;
  Philox4x32Block counter(std::uint32_t block) const { return {block, id, frame, kStreamTag}; }
};

// Uniform in [0, 1), 24 bits of resolution (exactly representable as float).
inline constexpr float kUniformStep = 1.0f / 16777216.0f;  // 2^-24
inline float uniform_from(std::uint32_t draw) {
  return static_cast<float>(draw >> 8) * kUniformStep;
}
// Uniform integer in [0, n), n > 0.
inline int below_from(std::uint32_t draw, int n) {
  return static_cast<int>((static_cast<std::uint64_t>(draw) * n) >> 32);
}

class RngStream {
 public:
  RngStream(std::uint64_t seed, std::uint32_t frame, Feature feature, std::uint32_t ant)
      : key_(seed, frame, feature, ant) {}

  std::uint32_t next_u32() {
    if (used_ == 4) {
      block_ = philox4x32(key_.key, key_.counter(block_index_++));
      used_ = 0;
    }
    return block_[used_++];
  }
  float uniform() { return uniform_from(next_u32()); }
  int below(int n) { return below_from(next_u32(), n); }

 private:
  StreamKey key_;
  std::uint32_t block_index_ = 0;
  Philox4x32Block block_{};
  int used_ = 4;
};

}  // namespace trailswarm
