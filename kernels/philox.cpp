// Philox4x32-10 over many counters at once: lane i of each of the four word vectors carries
// block first_block + i, so one vector round advances Lanes(d) blocks. Integer arithmetic, so
// every target gives the blocks of the scalar philox4x32 exactly (tests/test_rng.cpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/philox.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/philox.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
// hi and lo words of the 64-bit products a[i] * m, for every lane (MulEven covers even lanes,
// so odd lanes are shifted down for a second MulEven).
template <class D, class V>
HWY_INLINE void multiply_wide(D d, V a, std::uint32_t m, V& hi, V& lo) {
  const hn::Repartition<std::uint64_t, D> d64;
  const V factor = hn::Set(d, m);
  const V even = hn::BitCast(d, hn::MulEven(a, factor));
  const V odd =
      hn::BitCast(d, hn::MulEven(hn::BitCast(d, hn::ShiftRight<32>(hn::BitCast(d64, a))), factor));
  lo = hn::OddEven(hn::BitCast(d, hn::ShiftLeft<32>(hn::BitCast(d64, odd))), even);
  hi = hn::OddEven(odd, hn::BitCast(d, hn::ShiftRight<32>(hn::BitCast(d64, even))));
}
#endif

void PhiloxBlocks(const StreamKey& stream, std::uint32_t first_block, int count,
                  std::uint32_t* out) {
  int i = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<std::uint32_t> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (; i + lanes <= count; i += lanes) {
    auto c0 = hn::Add(hn::Iota(d, 0), hn::Set(d, first_block + static_cast<std::uint32_t>(i)));
    auto c1 = hn::Set(d, stream.id), c2 = hn::Set(d, stream.frame),
         c3 = hn::Set(d, StreamKey::kStreamTag);
    std::array<std::uint32_t, 2> key = stream.key;
    for (int round = 0; round < 10; ++round) {
      decltype(c0) hi0, lo0, hi1, lo1;
      multiply_wide(d, c0, kPhiloxMul0, hi0, lo0);
      multiply_wide(d, c2, kPhiloxMul1, hi1, lo1);
      c0 = hn::Xor(hn::Xor(hi1, c1), hn::Set(d, key[0]));
      c1 = lo1;
      c2 = hn::Xor(hn::Xor(hi0, c3), hn::Set(d, key[1]));
      c3 = lo0;
      key[0] += kPhiloxWeyl0;
      key[1] += kPhiloxWeyl1;
    }
    hn::StoreInterleaved4(c0, c1, c2, c3, d, out + 4 * i);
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
