// Philox4x32-10 over many counters at once: 64-bit lane i of each of the four word vectors
// carries block first_block + i in its low half, so one vector round advances Lanes(d) blocks
// and each 32x32->64 product is a single MulEven. Only the low halves are read (MulEven reads
// nothing else, and xor keeps halves apart), so the high halves may hold anything until the
// store (little-endian x86: the low word of a 64-bit lane is stored first). Integer arithmetic:
// every target gives the blocks of the scalar philox4x32 exactly (tests/test_rng.cpp).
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
  // Independent vector groups per round hide the multiply latency (arrays of vectors: x86 only).
  constexpr int kGroups = 4;
  using V = hn::Vec<decltype(d)>;
  // Words (0, 1) or (2, 3) of each block as one 64-bit value, low word first.
  const auto low_words = [&](V low, V high) {
    return hn::BitCast(
        d, hn::OddEven(hn::BitCast(d32, hn::ShiftLeft<32>(high)), hn::BitCast(d32, low)));
  };
  for (; i + kGroups * lanes <= count; i += kGroups * lanes) {
    V c0[kGroups], c1[kGroups], c2[kGroups], c3[kGroups];
    for (int g = 0; g < kGroups; ++g) {
      const auto first = first_block + static_cast<std::uint32_t>(i + g * lanes);
      c0[g] = hn::Add(hn::Iota(d, 0), hn::Set(d, first));
      c1[g] = hn::Set(d, stream.id);
      c2[g] = hn::Set(d, stream.frame);
      c3[g] = hn::Set(d, StreamKey::kStreamTag);
    }
    std::array<std::uint32_t, 2> key = stream.key;
    for (int round = 0; round < 10; ++round) {
      const auto key0 = hn::Set(d, key[0]), key1 = hn::Set(d, key[1]);
      for (int g = 0; g < kGroups; ++g) {
        const auto product0 = hn::MulEven(hn::BitCast(d32, c0[g]), multiplier0);
        const auto product1 = hn::MulEven(hn::BitCast(d32, c2[g]), multiplier1);
        c0[g] = hn::Xor(hn::Xor(hn::ShiftRight<32>(product1), c1[g]), key0);
        c1[g] = product1;
        c2[g] = hn::Xor(hn::Xor(hn::ShiftRight<32>(product0), c3[g]), key1);
        c3[g] = product0;
      }
      key[0] += kPhiloxWeyl0;
      key[1] += kPhiloxWeyl1;
    }
    for (int g = 0; g < kGroups; ++g) {
      hn::StoreInterleaved2(low_words(c0[g], c1[g]), low_words(c2[g], c3[g]), d,
                            reinterpret_cast<std::uint64_t*>(out + 4 * (i + g * lanes)));
    }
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
