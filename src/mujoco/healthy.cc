// Healthy ranges on s = (qpos, qvel), tested as gym v2 writes them.
#include "healthy.h"

#include <cmath>

namespace sges::mujoco::internal {
namespace {

// An open range fails NaN; a closed one, tested as gym v2's Humanoid does (done = x < low or x > high),
// passes it.
bool InRange(const HealthyRange& range, double x) {
  if (range.closed) return !(x < range.low || x > range.high);
  return range.low < x && x < range.high;
}

}  // namespace

bool Healthy(const TaskSpec& spec, const mjData* d) {
  auto s = [&](int i) { return i < spec.nq ? d->qpos[i] : d->qvel[i - spec.nq]; };
  if (spec.healthy_needs_finite_state) {
    for (int i = 0; i < spec.nq + spec.nv; ++i) {
      if (!std::isfinite(s(i))) return false;
    }
  }
  for (const HealthyRange& range : spec.healthy) {
    for (int i = range.first; i < range.first + range.count; ++i) {
      if (!InRange(range, s(i))) return false;
    }
  }
  return true;
}

}  // namespace sges::mujoco::internal
