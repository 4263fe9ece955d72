// The health test of a task's state (private to src/mujoco).
#pragma once

#include <mujoco/mujoco.h>

#include "sges/mujoco/task_spec.h"

namespace sges::mujoco::internal {

/// Returns whether d's state s = (qpos, qvel) passes spec's healthy ranges and, if asked, is finite.
bool Healthy(const TaskSpec& spec, const mjData* d);

}  // namespace sges::mujoco::internal
