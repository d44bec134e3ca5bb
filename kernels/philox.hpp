// Philox4x32-10 blocks generated many at a time by a SIMD kernel, and a buffered stream built on
// it that yields exactly the draws of RngStream (core/rng.hpp) at a fraction of the cost: the
// production swarm spends most of its time drawing random numbers otherwise.
#pragma once

#include <cstdint>

#include "core/rng.hpp"

namespace trailswarm::kernels {

// out[4 i + j] = word j of philox4x32(stream.key, stream.counter(first_block + i)), i < count.
void philox_blocks(const StreamKey& stream, std::uint32_t first_block, int count,
                   std::uint32_t* out);

// The draws of RngStream(seed, frame, feature, ant), refilled kBlocks blocks at a time.
class BufferedRngStream {
 public:
  BufferedRngStream(std::uint64_t seed, std::uint32_t frame, Feature feature, std::uint32_t ant)
      : key_(seed, frame, feature, ant) {}

  std::uint32_t next_u32() {
    if (used_ == kWords) refill();
    return words_[used_++];
  }
  float uniform() { return uniform_from(next_u32()); }
  int below(int n) { return below_from(next_u32(), n); }

 private:
  static constexpr int kBlocks = 32, kWords = 4 * kBlocks;
  void refill() {
    philox_blocks(key_, next_block_, kBlocks, words_);
    next_block_ += kBlocks;
    used_ = 0;
  }

  StreamKey key_;
  std::uint32_t next_block_ = 0;
  int used_ = kWords;
  alignas(64) std::uint32_t words_[kWords];
};

}  // namespace trailswarm::kernels
