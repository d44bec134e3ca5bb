#include "kernels/simd.hpp"

#include <cstdlib>
#include <stdexcept>

#include <hwy/highway.h>
#include <hwy/targets.h>

namespace trailswarm::simd {

namespace {
std::int64_t forced_bits = 0;  // the last force_target() argument
}  // namespace

std::vector<Target> available_targets() {
  // A forced target narrows Highway's idea of what the CPU supports, so lift it while listing.
  if (forced_bits) hwy::SetSupportedTargetsForTest(0);
  std::vector<Target> targets;
  for (std::int64_t bits : hwy::SupportedAndGeneratedTargets())
    targets.push_back({bits, hwy::TargetName(bits)});
  if (forced_bits) hwy::SetSupportedTargetsForTest(forced_bits);
  return targets;
}

Target active_target() {
  const std::int64_t supported = hwy::SupportedTargets() & HWY_TARGETS;
  const std::int64_t best = supported & -supported;  // lowest bit = best target
  return {best, hwy::TargetName(best)};
}

void force_target(std::int64_t bits) {
  forced_bits = bits;
  hwy::SetSupportedTargetsForTest(bits);
}

Target scalar_target() {
  return {HWY_BASELINE_SCALAR, hwy::TargetName(HWY_BASELINE_SCALAR)};
}

void apply_simd_environment() {
  const char* value = std::getenv("TRAILSWARM_SIMD");
  const std::string name = value ? value : "";
  if (name.empty() || name == "auto") return;
  if (name == "scalar") return force_target(scalar_target().bits);
  std::string names;
  for (const Target& t : available_targets()) {
    if (t.name == name) return force_target(t.bits);
    names += " " + t.name;
  }
  throw std::invalid_argument("TRAILSWARM_SIMD='" + name +
                              "' is not available here; use auto, scalar or one of:" + names);
}

}  // namespace trailswarm::simd
