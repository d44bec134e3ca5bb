// Philox4x32-10 over many counters at once: 64-bit lane i of each of the four word vectors
// carries block first_block + i in its low half, so one vector round advances Lanes(d) blocks
// and each 32x32->64 product is a single MulEven. Only the low halves are read (MulEven reads
// nothing else, and xor keeps halves apart), so the high halves may hold anything until the
// store (little-endian: the low word of a 64-bit lane is stored first). Integer arithmetic:
// every target gives the blocks of the scalar philox4x32 exactly (tests/test_rng.cpp).
//
// Four independent groups of blocks per loop iteration hide the multiply latency. A group's four
// words are separate locals: scalable vectors (SVE, RVV) cannot be array elements, and GCC kept an
// earlier version's arrays of vectors on the stack even on x86, where this is 2.5 times faster.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/philox.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/philox.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void PhiloxBlocks(const StreamKey& stream, std::uint32_t first_block, int count,
                  std::uint32_t* out) {
  int i = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<std::uint64_t> d;
  const hn::Repartition<std::uint32_t, decltype(d)> d32;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto multiplier0 = hn::Set(d32, kPhiloxMul0), multiplier1 = hn::Set(d32, kPhiloxMul1);
  using V = hn::Vec<decltype(d)>;
  // The counters of the Lanes(d) blocks from first_block + block.
  const auto start = [&](int block, V& c0, V& c1, V& c2, V& c3) {
    c0 = hn::Add(hn::Iota(d, 0), hn::Set(d, first_block + static_cast<std::uint32_t>(block)));
    c1 = hn::Set(d, stream.id);
    c2 = hn::Set(d, stream.frame);
    c3 = hn::Set(d, StreamKey::kStreamTag);
  };
  const auto round = [&](V key0, V key1, V& c0, V& c1, V& c2, V& c3) {
    const V product0 = hn::MulEven(hn::BitCast(d32, c0), multiplier0);
    const V product1 = hn::MulEven(hn::BitCast(d32, c2), multiplier1);
    c0 = hn::Xor(hn::Xor(hn::ShiftRight<32>(product1), c1), key0);
    c1 = product1;
    c2 = hn::Xor(hn::Xor(hn::ShiftRight<32>(product0), c3), key1);
    c3 = product0;
  };
  // Words (0, 1) or (2, 3) of each block as one 64-bit value, low word first.
  const auto low_words = [&](V low, V high) {
    return hn::BitCast(
        d, hn::OddEven(hn::BitCast(d32, hn::ShiftLeft<32>(high)), hn::BitCast(d32, low)));
  };
  const auto store = [&](int block, V c0, V c1, V c2, V c3) {
    hn::StoreInterleaved2(low_words(c0, c1), low_words(c2, c3), d,
                          reinterpret_cast<std::uint64_t*>(out + 4 * block));
  };
  std::array<std::array<std::uint32_t, 2>, 10> keys;  // of the ten rounds
  keys[0] = stream.key;
  for (int r = 1; r < 10; ++r)
    keys[r] = {keys[r - 1][0] + kPhiloxWeyl0, keys[r - 1][1] + kPhiloxWeyl1};
  // Groups of blocks: four at a time (named a, b, e, f), then one at a time.
  for (; i + 4 * lanes <= count; i += 4 * lanes) {
    V a0, a1, a2, a3, b0, b1, b2, b3, e0, e1, e2, e3, f0, f1, f2, f3;
    start(i, a0, a1, a2, a3);
    start(i + lanes, b0, b1, b2, b3);
    start(i + 2 * lanes, e0, e1, e2, e3);
    start(i + 3 * lanes, f0, f1, f2, f3);
    for (const auto& key : keys) {
      const V key0 = hn::Set(d, key[0]), key1 = hn::Set(d, key[1]);
      round(key0, key1, a0, a1, a2, a3);
      round(key0, key1, b0, b1, b2, b3);
      round(key0, key1, e0, e1, e2, e3);
      round(key0, key1, f0, f1, f2, f3);
    }
    store(i, a0, a1, a2, a3);
    store(i + lanes, b0, b1, b2, b3);
    store(i + 2 * lanes, e0, e1, e2, e3);
    store(i + 3 * lanes, f0, f1, f2, f3);
  }
  for (; i + lanes <= count; i += lanes) {
    V c0, c1, c2, c3;
    start(i, c0, c1, c2, c3);
    for (const auto& key : keys) round(hn::Set(d, key[0]), hn::Set(d, key[1]), c0, c1, c2, c3);
    store(i, c0, c1, c2, c3);
  }
#endif
  for (; i < count; ++i) {
    const Philox4x32Block block =
        philox4x32(stream.key, stream.counter(first_block + static_cast<std::uint32_t>(i)));
    for (int j = 0; j < 4; ++j) out[4 * i + j] = block[j];
  }
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(PhiloxBlocks);

void philox_blocks(const StreamKey& stream, std::uint32_t first_block, int count,
                   std::uint32_t* out) {
  HWY_DYNAMIC_DISPATCH(PhiloxBlocks)(stream, first_block, count, out);
}

}  // namespace trailswarm::kernels
#endif
