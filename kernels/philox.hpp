// Philox4x32-10 blocks generated many at a time by a SIMD kernel, and a buffered stream built on
// it that yields exactly the draws of RngStream (core/rng.hpp) at a fraction of the cost: the
// production swarm spends most of its time drawing random numbers otherwise.
#pragma once

#include <cassert>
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
  // Starts the stream of another p-ant, reusing the buffer.
  void restart(const StreamKey& key) {
    key_ = key;
    next_block_ = 0;
    used_ = filled_ = 0;
  }

  std::uint32_t next_u32() {
    if (used_ == filled_) refill();
    return words_[used_++];
  }
  float uniform() { return uniform_from(next_u32()); }
  int below(int n) { return below_from(next_u32(), n); }
  // The next n <= kMaxTake draws, consumed; kMaxTake words may be read from the pointer.
  static constexpr int kMaxTake = 8;
  const std::uint32_t* take(int n) {
    assert(n >= 0 && n <= kMaxTake);
    if (used_ + n > filled_) refill();
    const std::uint32_t* draws = words_ + used_;
    used_ += n;
    return draws;
  }

 private:
  static constexpr int kBlocks = 32, kWords = 4 * kBlocks;
  // Keeps the unused draws, then appends kBlocks new blocks.
  void refill() {
    const int kept = filled_ - used_;
    for (int i = 0; i < kept; ++i) words_[i] = words_[used_ + i];
    philox_blocks(key_, next_block_, kBlocks, words_ + kept);
    next_block_ += kBlocks;
    filled_ = kept + kWords;
    used_ = 0;
  }

  StreamKey key_;
  std::uint32_t next_block_ = 0;
  int used_ = 0, filled_ = 0;
  // kept (< kMaxTake) + kWords, then kMaxTake readable words past the last draw taken.
  std::uint32_t words_[kWords + 2 * kMaxTake] = {};
};

}  // namespace trailswarm::kernels
