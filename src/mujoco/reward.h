// The step reward of a task and its centre-of-mass coordinate (private to src/mujoco).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "sges/mujoco/task_spec.h"

namespace sges::mujoco::internal {

/// What the reward terms read about one step.
struct StepQuantities {
  double x_before = 0.0;             ///< The forward coordinate before the step.
  double x_after = 0.0;              ///< The forward coordinate after it.
  double dt = 0.0;                   ///< The step's duration, timestep * frame_skip.
  const double* action = nullptr;    ///< The action as Step received it.
  int action_size = 0;               ///< Its length (nu).
  const double* cfrc_ext = nullptr;  ///< mjData's cfrc_ext.
  int cfrc_ext_size = 0;             ///< Its length (6 nbody).
};

/// Returns the step reward: terms evaluated on q and added in order.
double StepReward(const std::vector<RewardTerm>& terms, const StepQuantities& q);

/// Returns the body_mass-weighted mean of xipos[:, 0] over all bodies of m, given their total mass.
double CenterOfMassX(const mjModel* m, const mjData* d, double total_mass);

}  // namespace sges::mujoco::internal
