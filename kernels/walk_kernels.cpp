// One source, compiled once per SIMD target by Highway (see map_kernels.cpp). The steps of one
// p-ant depend on each other, so the vector lanes run along a step: the centre term's boundary
// scan reads a row segment per vector, and the utilities take one action per lane. Every target
// makes the reference's IEEE operations in the reference's order, so it takes the same decisions.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/walk_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernels/lanes-inl.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "kernels/receptive_field.hpp"
#include "kernels/walk_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace trailswarm::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// How many pixels at distances 1, 2, ... from row[x] towards kDirection (+1 right, -1 left) in
// a row lie within [lo, hi], counting at most reach (all inside the row).
template <int kDirection>
HWY_INLINE int run_length(const float* row, int x, int reach, float lo, float hi) {
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  if (reach < lanes) {
    for (int distance = 1; distance <= reach; ++distance) {
      const float v = row[x + kDirection * distance];
      if (v < lo || v > hi) return distance - 1;
    }
    return reach;
  }
  const auto low = hn::Set(d, lo), high = hn::Set(d, hi);
  for (int first = 1;; first += lanes) {
    // The last vector ends exactly at reach; it may overlap the one before, whose pixels passed.
    first = std::min(first, reach - lanes + 1);
    const auto v = kDirection > 0 ? hn::LoadU(d, row + x + first)
                                  : hn::Reverse(d, hn::LoadU(d, row + x - first - lanes + 1));
    const intptr_t outside = hn::FindFirstTrue(d, hn::Or(hn::Lt(v, low), hn::Gt(v, high)));
    if (outside >= 0) return first + static_cast<int>(outside) - 1;
    if (first + lanes > reach) return reach;
  }
}

// Action lanes: lanes 0..4 are the five actions (kActions), 5..7 padding the argmax skips.
constexpr int kActionLanes = 8;
using ActionTag = hn::CappedTag<float, kActionLanes>;

// Applies body(d, i) to action lanes [i, i + Lanes(d)) until all kActionLanes are covered.
template <class Body>
HWY_INLINE void for_action_lanes(const Body& body) {
  const ActionTag d;
  for (int i = 0; i < kActionLanes; i += static_cast<int>(hn::Lanes(d))) body(d, i);
}

// The vector of action lanes [i, i + Lanes(d)) holding per_action[lane], built in registers:
// scalar stores read back as one vector would stall store-to-load forwarding. Padding lanes
// repeat action 0.
template <class D>
HWY_INLINE hn::Vec<D> action_vector(D d, int i, const float (&per_action)[kActions]) {
  const hn::RebindToSigned<D> di;
  const auto lane = IotaFrom(di, i);
  auto v = hn::Set(d, per_action[0]);
  for (int a = 1; a < kActions; ++a)
    v = hn::IfThenElse(hn::RebindMask(d, hn::Eq(lane, hn::Set(di, a))), hn::Set(d, per_action[a]),
                       v);
  return v;
}

// Whether whole field-sum vectors can come from row segments (interior, field step 1): needs all
// action lanes in one vector, which the target's vectors can hold (on SVE, whether they do depends
// on the CPU's vector length: see walk).
constexpr bool kSegmentFields = hn::MaxLanes(ActionTag()) >= kActionLanes;

// interior_field_sums at field step 1 as one vector: three row segments permuted into the action
// lanes, summed member by member in the same order. A segment may reach one pixel past its row
// (x - 4 on rows y and y - 1 when x = 3, x + 4 on row y - 2 when x = width - 4): as the fields
// are inside (fields_inside), that memory is the neighbouring row's, still within rows y - 2..y.
template <class D>
HWY_INLINE hn::Vec<D> segment_field_sums(D d, MapView map, int x, int y) {
  alignas(32) static constexpr std::int32_t kFirst[kActionLanes] = {3, 3, 4, 5, 5, 0, 0, 0};
  alignas(32) static constexpr std::int32_t kSecond[kActionLanes] = {2, 1, 3, 5, 6, 0, 0, 0};
  alignas(32) static constexpr std::int32_t kThird[kActionLanes] = {1, 0, 0, 0, 7, 0, 0, 0};
  alignas(32) static constexpr std::int32_t kOnRow[kActionLanes] = {-1, 0, 0, 0, -1, 0, 0, 0};
  const hn::RebindToSigned<D> di;
  const auto on_row = hn::RebindMask(d, hn::Ne(hn::Load(di, kOnRow), hn::Zero(di)));
  const auto row = hn::LoadU(d, map.row(y) + x - 4);      // x - 4 .. x + 3
  const auto up1 = hn::LoadU(d, map.row(y - 1) + x - 4);  // x - 4 .. x + 3
  const auto up2 = hn::LoadU(d, map.row(y - 2) + x - 3);  // x - 3 .. x + 4
  const auto pick = [&](auto v, const std::int32_t* lanes) {
    return hn::TableLookupLanes(v, hn::SetTableIndices(d, lanes));
  };
  const auto first = hn::IfThenElse(on_row, pick(row, kFirst), pick(up1, kFirst));
  const auto second = hn::IfThenElse(on_row, pick(row, kSecond), pick(up2, kSecond));
  const auto third = hn::IfThenElse(on_row, pick(row, kThird), hn::Set(d, -0.0f));  // x + -0 = x
  return hn::Add(hn::Add(first, second), third);
}

// The fields' pixel sums inside the map, their means near its edges (then divided by 1).
HWY_INLINE void scalar_field_sums(MapView map, int x, int y, int step, bool inside,
                                  float (&out)[kActions]) {
  if (inside) return interior_field_sums(map, x, y, step, out);
  for (int a = 0; a < kActions; ++a) out[a] = field_mean(map, x, y, step, a);
}

// One p-ant of a batch, in registers while it walks.
struct AntState {
  int x, y, prev_action;
  float path_sum, path_appearance_sum;
  int path_length;
  PathPixel* path;
};

HWY_INLINE void walk(const WalkParams& params, const WalkMaps& maps, AntState& ant,
                     BufferedRngStream& rng) {
  const MapView c = maps.c, p = maps.p, b = maps.b;
  const bool appearance = params.alpha_appearance != 0;  // skipped: + 0 B is exact
  alignas(32) static constexpr auto kDx = [] {
    std::array<std::int32_t, kActionLanes> dx{};
    for (int a = 0; a < kActions; ++a) dx[a] = kMove[a].dx;
    return dx;
  }();
  alignas(32) static constexpr float kAhead[kActionLanes] = {0.0f, 0.5f, 1.0f, 0.5f, 0.0f};
  // Pixel counts of the fields: interior sums are divided by them, edge means by 1.
  alignas(32) static constexpr float kInteriorCount[kActionLanes] = {3, 2, 2, 2, 3, 1, 1, 1};
  alignas(32) static constexpr float kMeanCount[kActionLanes] = {1, 1, 1, 1, 1, 1, 1, 1};
  const int scan = params.centre_max_scan;
  // All action lanes in one vector of this CPU (SVE's vector length is known at run time only).
  const bool segments_fit = kSegmentFields && hn::Lanes(ActionTag()) >= kActionLanes;
  float gamma = params.gamma0;
  for (int iteration = 0; iteration < params.iterations; ++iteration) {
    const int x = ant.x, y = ant.y, prev = ant.prev_action;
    // Field sums (means near the map's edges), divided by count in the lanes below.
    // (b_field zeroed: read only with appearance, which GCC cannot see through the lambda.)
    float c_field[kActions], p_field[kActions], b_field[kActions] = {};
    const bool inside = fields_inside(c, x, y, params.field_step);
    const float* const count = inside ? kInteriorCount : kMeanCount;
    const bool segments = segments_fit && inside && params.field_step == 1;  // summed below
    if (!segments) {
      scalar_field_sums(c, x, y, params.field_step, inside, c_field);
      scalar_field_sums(p, x, y, params.field_step, inside, p_field);
      if (appearance) scalar_field_sums(b, x, y, params.field_step, inside, b_field);
    }
    const float length = static_cast<float>(ant.path_length);
    const float c_mean = ant.path_sum / length;
    const CentreBounds bounds = centre_bounds(params.centre_boundary, params.centre_threshold,
                                              c_mean, ant.path_appearance_sum / length);
    const float* row = (bounds.on_appearance ? b : c).row(y);
    const int to_left = run_length<-1>(row, x, std::min(scan, x), bounds.lo, bounds.hi);
    const int to_right =
        run_length<+1>(row, x, std::min(scan, c.width - 1 - x), bounds.lo, bounds.hi);
    PathPixel& here = ant.path[ant.path_length - 1];
    here.x0 = x - to_left;
    here.x1 = x + to_right;
    const std::uint32_t* draws = rng.take(kActions);
    // The utilities of spec 4.5, lane per action, in the reference's order of operations.
    alignas(32) float utility[kActionLanes];
    for_action_lanes([&](auto d, int i) {
      const hn::RebindToSigned<decltype(d)> di;
      const hn::RebindToUnsigned<decltype(d)> du;
      const auto one = hn::Set(d, 1.0f);
      const auto q =
          hn::Mul(hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<8>(hn::LoadU(du, draws + i)))),
                  hn::Set(d, kUniformStep));  // uniform_from
      const auto dx = hn::LoadU(di, kDx.data() + i);
      const auto field_count = hn::LoadU(d, count + i);
      const auto field_sums = [&](MapView map, const float(&sums)[kActions]) {
        if constexpr (kSegmentFields)
          if (segments) return segment_field_sums(d, map, x, y);
        return action_vector(d, i, sums);
      };
      const auto greedy = hn::Div(field_sums(c, c_field), field_count);
      const auto track = hn::Sub(one, hn::Abs(hn::Sub(greedy, hn::Set(d, c_mean))));
      const auto off_centre =
          hn::Abs(hn::Sub(hn::Add(hn::Set(di, to_left), dx), hn::Sub(hn::Set(di, to_right), dx)));
      const auto centre = hn::Min(
          hn::Max(hn::Sub(one, hn::Div(hn::ConvertTo(d, off_centre),
                                       hn::Set(d, static_cast<float>(to_left + to_right + 1)))),
                  hn::Zero(d)),
          one);
      const auto turn = hn::ConvertTo(d, hn::Abs(hn::Sub(IotaFrom(di, i), hn::Set(di, prev))));
      const auto commit = hn::Sub(one, hn::Mul(turn, hn::Set(d, 0.25f)));  // x / 4, exactly
      auto sum = hn::Mul(hn::Set(d, params.alpha_greedy), greedy);
      sum = hn::Add(sum, hn::Mul(hn::Set(d, params.alpha_track), track));
      sum = hn::Add(sum, hn::Mul(hn::Set(d, params.alpha_centre), centre));
      sum = hn::Add(sum, hn::Mul(hn::Set(d, params.alpha_ahead), hn::LoadU(d, kAhead + i)));
      sum = hn::Add(sum, hn::Mul(hn::Set(d, params.alpha_commit), commit));
      if (appearance)
        sum = hn::Add(sum, hn::Mul(hn::Set(d, params.alpha_appearance),
                                   hn::Div(field_sums(b, b_field), field_count)));
      sum = hn::Add(sum, hn::Div(field_sums(p, p_field), field_count));
      sum = hn::Add(sum, hn::Mul(hn::Set(d, gamma), q));
      hn::StoreU(sum, d, utility + i);
    });
    int best_action = 0;  // the first action of highest utility
    float best = -INFINITY;
    for (int a = 0; a < kActions; ++a)
      if (utility[a] > best) {
        best = utility[a];
        best_action = a;
      }
    // Loop rule: straight back to the previous pixel -> a uniformly random action.
    if ((best_action == 0 && prev == kActions - 1) || (best_action == kActions - 1 && prev == 0))
      best_action = rng.below(kActions);
    const int nx = x + kMove[best_action].dx, ny = y + kMove[best_action].dy;
    if (!c.contains(nx, ny)) return;
    ant.x = nx;
    ant.y = ny;
    ant.prev_action = best_action;
    ant.path_sum += c.at(nx, ny);
    ant.path_appearance_sum += b.at(nx, ny);
    ant.path[ant.path_length++] = {nx, ny, nx, nx};
    gamma *= params.gamma_decay;
  }
}

void WalkBatch(const WalkParams& params, const WalkMaps& maps, const AntBatch& batch) {
  for (int i = 0; i < batch.count; ++i) {
    if (batch.path_length[i] == 0) continue;  // not created
    PathPixel* const path = batch.paths + static_cast<std::ptrdiff_t>(i) * batch.path_stride;
    AntState ant{batch.x[i],
                 batch.y[i],
                 batch.prev_action[i],
                 batch.path_sum[i],
                 batch.path_appearance_sum[i],
                 batch.path_length[i],
                 path};
    walk(params, maps, ant, batch.rng[i]);
    batch.x[i] = ant.x;
    batch.y[i] = ant.y;
    batch.prev_action[i] = ant.prev_action;
    batch.path_sum[i] = ant.path_sum;
    batch.path_appearance_sum[i] = ant.path_appearance_sum;
    batch.path_length[i] = ant.path_length;
  }
}

}  // namespace trailswarm::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trailswarm::kernels {

HWY_EXPORT(WalkBatch);

void walk_batch(const WalkParams& params, const WalkMaps& maps, const AntBatch& batch) {
  HWY_DYNAMIC_DISPATCH(WalkBatch)(params, maps, batch);
}

}  // namespace trailswarm::kernels
#endif
