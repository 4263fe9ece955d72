// One episode of a policy (linear or an MLP, rl/policy_network.h) acting on the filtered observation.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sges/rl/environment.h"
#include "sges/rl/observation_filter.h"
#include "sges/rl/policy_network.h"
#include "sges/rl/running_stat.h"

namespace sges::rl {

/// What one episode produced.
struct EpisodeResult {
  double total_return = 0.0;  ///< Sum of rewards.
  std::int64_t steps = 0;     ///< Environment steps taken.
  bool unstable = false;      ///< The simulation diverged and ended the episode.
};

/// Per-worker buffers of RunEpisode, so that an episode allocates nothing.
struct RolloutScratch {
  Eigen::VectorXd observation;  ///< Raw observation.
  Eigen::VectorXd filtered;     ///< Normalised observation.
  Eigen::VectorXd action;       ///< Policy output.
  PolicyScratch policy;         ///< The network's hidden activations.
};

/// Runs one episode of the policy theta of network from a reset with seed, for at most max_steps steps;
/// every observation the policy acts on is pushed to observed when it is not null. A step that writes a
/// non-finite observation ends the episode as unstable; a reset that does throws std::runtime_error, and a
/// network or theta whose sizes are not the task's std::invalid_argument.
EpisodeResult RunEpisode(Environment& env, const PolicyNetwork& network,
                         const Eigen::Ref<const Eigen::VectorXd>& theta, const FilterSnapshot& filter,
                         std::uint64_t seed, int max_steps, RunningStat* observed, RolloutScratch* scratch);

/// Runs one episode of the linear policy theta (row-major W, action_size x observation_size), as above.
EpisodeResult RunEpisode(Environment& env, const Eigen::Ref<const Eigen::VectorXd>& theta,
                         const FilterSnapshot& filter, std::uint64_t seed, int max_steps,
                         RunningStat* observed, RolloutScratch* scratch);

}  // namespace sges::rl
