#include "sges/rl/rollout.h"

#include <stdexcept>
#include <string>

namespace sges::rl {

EpisodeResult RunEpisode(Environment& env, const PolicyNetwork& network,
                         const Eigen::Ref<const Eigen::VectorXd>& theta, const FilterSnapshot& filter,
                         std::uint64_t seed, int max_steps, RunningStat* observed, RolloutScratch* scratch) {
  const int obs = env.observation_size(), act = env.action_size();
  if (network.observation_size() != obs || network.action_size() != act) {
    throw std::invalid_argument("RunEpisode: the policy maps " + std::to_string(network.observation_size()) +
                                " observations to " + std::to_string(network.action_size()) + " actions, " +
                                env.name() + " has " + std::to_string(obs) + " and " + std::to_string(act));
  }
  if (theta.size() != network.parameter_count()) {
    throw std::invalid_argument("RunEpisode: policy has " + std::to_string(theta.size()) + " parameters, " +
                                env.name() + " needs " + std::to_string(network.parameter_count()));
  }
  scratch->observation.resize(obs);
  scratch->filtered.resize(obs);
  scratch->action.resize(act);
  EpisodeResult result;
  env.Reset(seed, scratch->observation);
  if (!scratch->observation.allFinite()) {
    throw std::runtime_error(env.name() + ": Reset(seed = " + std::to_string(seed) +
                             ") wrote a non-finite observation");
  }
  for (int t = 0; t < max_steps; ++t) {
    if (observed) observed->Push(scratch->observation);
    filter.Apply(scratch->observation, scratch->filtered);
    network.Act(theta, scratch->filtered, scratch->action, &scratch->policy);
    StepResult step = env.Step(scratch->action, scratch->observation);
    // A non-finite observation is a diverged simulation whatever the task says: it ends the episode
    // before the filter or the policy sees it (MuJoCo's tasks flag it themselves).
    if (!step.unstable && !scratch->observation.allFinite()) step.unstable = step.done = true;
    result.total_return += step.reward;
    ++result.steps;
    if (step.unstable) result.unstable = true;
    if (step.done) break;
  }
  return result;
}

EpisodeResult RunEpisode(Environment& env, const Eigen::Ref<const Eigen::VectorXd>& theta,
                         const FilterSnapshot& filter, std::uint64_t seed, int max_steps,
                         RunningStat* observed, RolloutScratch* scratch) {
  return RunEpisode(env, PolicyNetwork(env.observation_size(), env.action_size()), theta, filter, seed,
                    max_steps, observed, scratch);
}

}  // namespace sges::rl
