// The specs of the six Gym v2 locomotion tasks (gym 0.15.3), to run as they are or to start a task from.
#pragma once

#include <string>
#include <vector>

#include "sges/mujoco/task_spec.h"

namespace sges::mujoco {

/// Returns the specs of HalfCheetah, Swimmer, Ant, Humanoid, Hopper and Walker2d (v2), in that order.
const std::vector<TaskSpec>& GymTaskSpecs();

/// Returns the spec with this Gym id; throws std::invalid_argument naming it and the valid ids if unknown.
const TaskSpec& GymTaskSpec(const std::string& name);

}  // namespace sges::mujoco
