#include <cstdio>

#include "commands.h"
#include "sges/config.h"
#if SGES_HAS_MUJOCO
#include "sges/mujoco/environments.h"
#endif

namespace sges::cli {

void PrintEnvironments(std::ostream& out) {
#if SGES_HAS_MUJOCO
  out << "environments (--env), the Gym v2 locomotion tasks on MuJoCo:\n";
  char line[256];
  std::snprintf(line, sizeof(line), "  %-15s %5s %5s %10s %9s %8s\n", "name", "obs", "act", "frame_skip",
                "timestep", "max_steps");
  out << line;
  for (const auto& e : mujoco::ListEnvironments()) {
    std::snprintf(line, sizeof(line), "  %-15s %5d %5d %10d %9g %8d\n", e.name.c_str(), e.observation_size,
                  e.action_size, e.frame_skip, e.timestep, e.max_episode_steps);
    out << line;
  }
#else
  out << "environments (--env): none (this sges was built without MuJoCo)\n";
#endif
}

}  // namespace sges::cli
