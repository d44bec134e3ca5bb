// Per-target helper shared by the Highway kernel files (included once per target, hence the
// toggle guard instead of #pragma once).
#if defined(TRAILSWARM_KERNELS_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TRAILSWARM_KERNELS_LANES_INL_H_
#undef TRAILSWARM_KERNELS_LANES_INL_H_
#else
#define TRAILSWARM_KERNELS_LANES_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Applies body(d, i) over [begin, end): full vectors first, then single lanes, so every element
// sees the same operations whatever the target's vector width.
template <class Body>
HWY_INLINE void for_each_lane_block(int begin, int end, const Body& body) {
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  int i = begin;
  for (; i + lanes <= end; i += lanes) body(d, i);
  const hn::CappedTag<float, 1> d1;
  for (; i < end; ++i) body(d1, i);
}

// first, first + 1, ... in the lanes: Iota(d, first), as Iota(d, 0) plus first. Highway 1.0.3's
// Iota fills an array lane by lane and loads it, a store-forwarding stall each time; from a
// constant, the compiler folds it into one constant vector. (ShapeSum: 215 -> 141 ns.)
template <class D, typename T>
HWY_INLINE hn::VFromD<D> IotaFrom(D d, T first) {
  return hn::Add(hn::Iota(d, 0), hn::Set(d, static_cast<hn::TFromD<D>>(first)));
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TRAILSWARM_KERNELS_LANES_INL_H_
