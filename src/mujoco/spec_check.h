// Validation of a TaskSpec against the model it runs on (private to src/mujoco).
#pragma once

#include <mujoco/mujoco.h>

#include "sges/mujoco/task_spec.h"

namespace sges::mujoco::internal {

/// Throws std::invalid_argument, naming the task and the field, unless spec is valid and fits model m.
void CheckTaskSpec(const TaskSpec& spec, const mjModel* m);

}  // namespace sges::mujoco::internal
