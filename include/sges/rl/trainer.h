// The RL training loop of the authors' sges.py on the Loop: rollouts, filter merge and evaluation episodes
// as its observers.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sges/core/options_description.h"
#include "sges/eval/evaluator.h"
#include "sges/loop/loop.h"
#include "sges/rl/environment.h"
#include "sges/rl/observation_filter.h"
#include "sges/rl/rollout_objective.h"
#include "sges/strategy.h"

namespace sges::rl {

/// Options of the training loop (the strategy has its own).
struct TrainerOptions {
  std::uint64_t seed = 0;           ///< Run seed (reset noise; the strategy's directions use its own copy).
  std::int64_t max_timesteps = 0;   ///< Stop once this many training steps are done (0: no limit).
  std::int64_t max_iterations = 0;  ///< Stop after this many iterations (0: no limit).
  int eval_every = 10;              ///< Evaluate every this many iterations (and after the last).
  int eval_episodes = 20;           ///< Evaluation episodes, filter frozen, not counted in timesteps.
  int episode_steps = 0;            ///< Step cap of an episode (0: the task's limit, 1000).
  PairResets pair_resets = PairResets::kShared;  ///< Where the members of a training pair start.
  int hidden = 0;   ///< Width of the policy's first tanh hidden layer (0: the linear policy).
  int hidden2 = 0;  ///< Width of a second tanh hidden layer (0: none; needs hidden).

  /// Returns the hidden layers' widths: {}, {hidden} or {hidden, hidden2}.
  std::vector<int> HiddenLayers() const;
  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<TrainerOptions>& Description();
  /// Returns true if usable; otherwise writes the offending field and value to why.
  bool IsValid(Refusal* why = nullptr) const;
};

/// Mean, spread and extremes of evaluation returns.
struct ReturnSummary {
  double mean = std::numeric_limits<double>::quiet_NaN();        ///< Mean return.
  double std = std::numeric_limits<double>::quiet_NaN();         ///< Population standard deviation.
  double min = std::numeric_limits<double>::quiet_NaN();         ///< Smallest return.
  double max = std::numeric_limits<double>::quiet_NaN();         ///< Largest return.
  int episodes = 0;                                              ///< Episodes run.
  double mean_steps = std::numeric_limits<double>::quiet_NaN();  ///< Mean episode length in steps.
};

/// One row of progress.csv.
struct TrainRecord {
  std::int64_t iteration = 0;  ///< Completed iterations.
  std::int64_t timesteps = 0;  ///< Training environment steps so far.
  std::int64_t episodes = 0;   ///< Training episodes so far.
  double train_return_mean = std::numeric_limits<double>::quiet_NaN();  ///< Mean return of this batch.
  ReturnSummary eval;  ///< Evaluation after this iteration (episodes = 0 if none).
  double alpha = std::numeric_limits<double>::quiet_NaN();  ///< The strategy's alpha.
  std::int64_t unstable_episodes = 0;  ///< Episodes so far that ended in a diverged simulation.
  double seconds = 0.0;                ///< Wall-clock seconds so far.
  double steps_per_second = 0.0;       ///< Training steps per second in this iteration.
};

/// Trains a policy (linear, or the MLP of TrainerOptions::hidden) on a Loop over the rollout objective: each
/// iteration asks the strategy for candidates, rolls them out on the evaluator's workers, merges their
/// observation statistics in candidate order (an observer), tells the values, and runs the evaluation
/// episodes when due (another observer). The stop rules are Done()'s, which the caller checks between
/// Step()s.
class Trainer {
 public:
  /// Takes the task, a strategy over the policy's parameters (PolicyNetwork::parameter_count(): the
  /// network() of the options' hidden layers on the task), and the evaluator. Start the strategy at
  /// InitialPolicy(): zero for the linear policy.
  Trainer(std::unique_ptr<Environment> env, std::unique_ptr<Strategy> strategy, const TrainerOptions& options,
          Evaluator* evaluator);
  /// Destroys the trainer and its loop.
  ~Trainer();

  /// Returns true once a stop rule holds: the budget, or the strategy's StopReason() (CMA-ES's condition).
  bool Done() const;
  /// Returns the strategy's StopReason(): why training ended before its budget, or "".
  std::string StopReason() const { return strategy_->StopReason(); }
  /// Runs one iteration (and its evaluation when due) and returns its row; throws NonFiniteUpdate if the
  /// strategy refuses the values' update.
  TrainRecord Step();
  /// Evaluates the current policy for episodes episodes with the filter frozen (not counted).
  ReturnSummary Evaluate(int episodes);
  /// Returns the strategy.
  const Strategy& strategy() const { return *strategy_; }
  /// Returns the observation filter.
  const ObservationFilter& filter() const { return filter_; }
  /// Returns the training steps so far.
  std::int64_t timesteps() const { return timesteps_; }
  /// Returns the task's name.
  std::string env_name() const { return objective_.name(); }
  /// Returns the options.
  const TrainerOptions& options() const { return options_; }
  /// Returns the policy's shape.
  const PolicyNetwork& network() const { return objective_.network(); }
  /// Returns the policy as JSON: weights, filter, env, sizes, hidden widths (an MLP's only) and iteration
  /// (fields in extra are added).
  nlohmann::json PolicyJson(const nlohmann::json& extra) const;
  /// Writes the complete state (strategy, filter, counters) for a bit-identical resume.
  void SaveState(nlohmann::json* state) const;
  /// Restores what SaveState wrote; throws std::invalid_argument, leaving the trainer as it was, if it
  /// belongs to another run or holds a value no run produces (a negative count, for one).
  void LoadState(const nlohmann::json& state);

 private:
  class Rollouts;
  class Evaluations;
  // LoadState without the restore on failure.
  void LoadStateUnchecked(const nlohmann::json& state);
  RolloutObjective objective_;
  std::unique_ptr<Strategy> strategy_;
  TrainerOptions options_;
  Evaluator* evaluator_;
  ObservationFilter filter_;
  std::int64_t timesteps_ = 0;
  std::int64_t episodes_ = 0;
  std::int64_t unstable_ = 0;
  double seconds_ = 0.0;
  std::unique_ptr<Rollouts> rollouts_;
  std::unique_ptr<Evaluations> evaluations_;
  std::unique_ptr<Loop> loop_;  // started by the first Step after construction or LoadState
};

/// Returns the policy's starting parameters for a run of options on env: PolicyNetwork::InitialParameters
/// of options.HiddenLayers() and options.seed (zero for the linear policy); throws OptionError if options
/// are refused.
Eigen::VectorXd InitialPolicy(const Environment& env, const TrainerOptions& options);

/// Reads a policy written by Trainer::PolicyJson: weights (the layout of PolicyNetwork) and the frozen
/// filter.
struct Policy {
  std::string env;           ///< Gym id.
  int observation_size = 0;  ///< Observation length.
  int action_size = 0;       ///< Action length.
  std::vector<int> hidden;   ///< Hidden layers' widths (empty: linear; "hidden" absent from the file).
  Eigen::VectorXd weights;   ///< The network's parameters: row-major W if linear.
  FilterSnapshot filter;     ///< Normalisation.
  /// Returns the network the weights are for.
  PolicyNetwork network() const { return PolicyNetwork(observation_size, action_size, hidden); }
  /// Parses a policy file's JSON; throws std::invalid_argument naming what is missing or inconsistent.
  static Policy FromJson(const nlohmann::json& doc);
};

/// Writes the filter snapshot (infinite std entries as null).
nlohmann::json ToJson(const FilterSnapshot& filter);
/// Reads what ToJson wrote; throws std::invalid_argument if the lengths differ from n, a mean is not finite
/// or a std is not above 0 (null: infinite).
FilterSnapshot FilterFromJson(const nlohmann::json& doc, int n);

/// Evaluates a policy for episodes episodes with seeds from seed on the evaluator's workers.
ReturnSummary EvaluatePolicy(const Policy& policy, std::unique_ptr<Environment> env, std::uint64_t seed,
                             int episodes, Evaluator* evaluator);

}  // namespace sges::rl
