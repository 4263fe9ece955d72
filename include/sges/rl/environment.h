// The interface every reinforcement-learning task implements (MuJoCo locomotion and test doubles).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

namespace sges::rl {

/// What one environment step returns.
struct StepResult {
  double reward = 0.0;  ///< Reward of this step.
  bool done = false;    ///< The episode ended by the task's termination rule (not by the step limit).
  bool unstable = false;  ///< The simulation diverged (non-finite state or an engine warning); done is set too.
};

/// An episodic task. Not thread-safe: use one instance per worker (Clone shares read-only data).
class Environment {
 public:
  virtual ~Environment() = default;
  /// Returns the task's name, for example "HalfCheetah-v2".
  virtual std::string name() const = 0;
  /// Returns the length of an observation vector.
  virtual int observation_size() const = 0;
  /// Returns the length of an action vector.
  virtual int action_size() const = 0;
  /// Returns the step limit of one episode (the TimeLimit wrapper's max_episode_steps).
  virtual int max_episode_steps() const = 0;
  /// Starts an episode with reset noise drawn from seed and writes the first observation (finite).
  virtual void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) = 0;
  /// Applies an action for one step and writes the next observation (a non-finite one counts as unstable).
  virtual StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation) = 0;
  /// Returns a new independent instance of the same task that shares read-only data with this one.
  virtual std::unique_ptr<Environment> Clone() const = 0;
};

}  // namespace sges::rl
