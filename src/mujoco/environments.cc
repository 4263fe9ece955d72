// The task registry: ListEnvironments and MakeEnvironment over the Gym v2 specs.
#include "sges/mujoco/environments.h"

#include <stdexcept>

#include "sges/mujoco/gym_tasks.h"
#include "sges/mujoco/mujoco_env.h"

namespace sges::mujoco {

std::vector<EnvironmentInfo> ListEnvironments() {
  std::vector<EnvironmentInfo> out;
  for (const TaskSpec& spec : GymTaskSpecs()) {
    out.push_back({spec.name, spec.model_file, ObservationSize(spec), spec.nu, spec.frame_skip, spec.timestep,
                   spec.max_episode_steps});
  }
  return out;
}

std::unique_ptr<rl::Environment> MakeEnvironment(const std::string& name) {
  std::string valid;
  for (const TaskSpec& spec : GymTaskSpecs()) {
    if (spec.name == name) return std::make_unique<MujocoEnv>(spec);
    valid += (valid.empty() ? "" : ", ") + spec.name;
  }
  throw std::invalid_argument("MakeEnvironment: unknown environment '" + name + "' (valid: " + valid + ")");
}

}  // namespace sges::mujoco
