// Policy search as an Objective: f(theta) = -(return of one episode), plus what each rollout observed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sges/objective.h"
#include "sges/rl/environment.h"
#include "sges/rl/policy_network.h"
#include "sges/rl/rollout.h"

namespace sges::rl {

/// What the rollout of one candidate left besides its value.
struct RolloutRecord {
  EpisodeResult episode;  ///< Return, steps, stability.
  RunningStat observed;   ///< Observations the policy acted on (training batches only).
};

/// Whether a batch trains (reset noise per antithetic pair, observations recorded) or evaluates.
enum class RolloutMode {
  kTrain,     ///< Reset seed from (seed, iteration, pair or candidate, as PairResets says); observed.
  kEvaluate,  ///< Reset seed from (seed, iteration, episode) in a separate stream; nothing is recorded.
};

/// Where the two members of an antithetic pair start in a training batch.
enum class PairResets {
  kShared,       ///< One reset seed per pair: theta + sigma eps and theta - sigma eps start alike.
  kIndependent,  ///< One reset seed per candidate, as the authors' RL code and ARS roll out.
};

/// Returns "shared" or "independent"; "invalid PairResets (n)" for n outside them.
std::string ToString(PairResets resets);
/// Parses "shared" or "independent"; throws std::invalid_argument naming the value otherwise.
PairResets PairResetsFromString(const std::string& text);

/// The shared, per-batch side of a RolloutObjective: the frozen filter and one record per candidate.
///
/// Evaluate() is const and runs concurrently on clones; each call writes only the record of its own
/// candidate index, and the trainer reads the records after the batch, in index order.
struct RolloutBatchState {
  FilterSnapshot filter;                   ///< Normalisation in force for the batch.
  RolloutMode mode = RolloutMode::kTrain;  ///< Train or evaluate.
  std::vector<RolloutRecord> records;      ///< One per candidate.
};

/// Minimises -(episode return) of a policy (linear, or an MLP of the hidden widths) on an environment.
class RolloutObjective final : public Objective {
 public:
  /// Takes a prototype environment; episodes last at most max_steps (0: the task's own limit); the policy
  /// has the hidden tanh layers of these widths (none: linear).
  RolloutObjective(std::unique_ptr<Environment> env, std::uint64_t seed, int max_steps = 0,
                   PairResets pair_resets = PairResets::kShared, const std::vector<int>& hidden = {});
  int dimension() const override;
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const override;
  ThreadSafety thread_safety() const override { return ThreadSafety::kNone; }
  std::unique_ptr<Objective> Clone() const override;
  std::string name() const override { return env_->name(); }
  /// Returns 3 (return, steps, unstable) in evaluation batches, 4 + 2 n (plus count, mean, m2) in training.
  int side_size() const override;
  /// Writes the record of candidate: return, steps, unstable, then count, mean (n) and m2 (n) if training.
  void PackSide(int candidate, double* out) const override;
  /// Restores the record of candidate from what PackSide wrote.
  void UnpackSide(int candidate, const double* in) const override;

  /// Prepares the records of a batch of size candidates under filter (call before evaluating it); throws
  /// std::invalid_argument if mode is no RolloutMode.
  void BeginBatch(int size, const FilterSnapshot& filter, RolloutMode mode);
  /// Returns the batch state (filled by Evaluate).
  const RolloutBatchState& batch() const { return *batch_; }
  /// Returns the environment of this instance.
  Environment& environment() const { return *env_; }
  /// Returns the episode step cap.
  int max_steps() const { return max_steps_; }
  /// Returns where the members of a training pair start.
  PairResets pair_resets() const { return pair_resets_; }
  /// Returns the policy's shape.
  const PolicyNetwork& network() const { return network_; }
  /// Returns the reset seed of a training pair or an evaluation episode; throws std::invalid_argument if mode
  /// is no RolloutMode.
  std::uint64_t ResetSeed(RolloutMode mode, std::uint64_t iteration, std::uint32_t index) const;

 private:
  RolloutObjective(std::unique_ptr<Environment> env, std::uint64_t seed, int max_steps,
                   PairResets pair_resets, const std::vector<int>& hidden,
                   std::shared_ptr<RolloutBatchState> batch);
  // The network of env's sizes; throws std::invalid_argument if env is null.
  static PolicyNetwork NetworkFor(const Environment* env, const std::vector<int>& hidden);

  std::unique_ptr<Environment> env_;
  std::uint64_t seed_;
  int max_steps_;
  PairResets pair_resets_;
  PolicyNetwork network_;
  std::shared_ptr<RolloutBatchState> batch_;
  std::unique_ptr<RolloutScratch> scratch_;
};

}  // namespace sges::rl
