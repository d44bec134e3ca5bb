// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11). Every p-ant owns a stream
// keyed by (seed, frame index, feature, p-ant index), so its draws do not depend on how many
// threads run or on the order in which p-ants are scheduled.
#pragma once

#include <array>
#include <cstdint>

namespace trailswarm {

using Philox4x32Block = std::array<std::uint32_t, 4>;

// One Philox4x32-10 block for (key, counter). Inline: the swarm draws several per p-ant step.
inline Philox4x32Block philox4x32(std::array<std::uint32_t, 2> key, Philox4x32Block ctr) {
  constexpr std::uint32_t kMul0 = 0xD2511F53u, kMul1 = 0xCD9E8D57u;
  constexpr std::uint32_t kWeyl0 = 0x9E3779B9u, kWeyl1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(kMul0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kMul1) * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    key[0] += kWeyl0;
    key[1] += kWeyl1;
  }
  return ctr;
}

// Which map a p-ant lives on; also the feature index of its RNG stream.
enum class Feature : std::uint32_t { kIntensity = 0, kColour = 1 };

class RngStream {
 public:
  RngStream(std::uint64_t seed, std::uint32_t frame, Feature feature, std::uint32_t ant)
      : key_{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)},
        frame_(frame),
        stream_((static_cast<std::uint32_t>(feature) << 31) ^ ant) {}

  std::uint32_t next_u32() {
    if (used_ == 4) {
      block_ = philox4x32(key_, {block_index_++, stream_, frame_, 0x7261696cu});
      used_ = 0;
    }
    return block_[used_++];
  }
  // Uniform in [0, 1), 24 bits of resolution (exactly representable as float).
  float uniform() { return static_cast<float>(next_u32() >> 8) * (1.0f / 16777216.0f); }
  // Uniform integer in [0, n), n > 0.
  int below(int n) { return static_cast<int>((static_cast<std::uint64_t>(next_u32()) * n) >> 32); }

 private:
  std::array<std::uint32_t, 2> key_;
  std::uint32_t frame_;
  std::uint32_t stream_;
  std::uint32_t block_index_ = 0;
  Philox4x32Block block_{};
  int used_ = 4;
};

}  // namespace trailswarm
