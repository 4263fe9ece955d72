// Loop: one run of Ask / Evaluate / Tell on a strategy, with a list of observers (stop rules, recorders,
// probes) called at each step; Minimize and rl::Trainer both run on it.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <vector>

#include "sges/eval/evaluator.h"
#include "sges/loop/observer.h"
#include "sges/loop/run_result.h"
#include "sges/objective.h"
#include "sges/strategy.h"

namespace sges {

/// What to do when the objective returns NaN or infinity.
enum class NonFinitePolicy {
  kStop,  ///< End the run with kNonFiniteValue, naming the iteration and evaluation.
  kSkip,  ///< Leave the evaluation out of the update and go on: its pair (ES family) or candidate (CMA-ES).
};

/// What the loop itself does, apart from its observers.
struct LoopSettings {
  NonFinitePolicy non_finite = NonFinitePolicy::kStop;  ///< What a NaN or infinite candidate value does.
  bool record_loss = true;  ///< Evaluate f at the iterate for row 0 and after every iteration.
};

/// Throws std::invalid_argument if strategy cannot continue previous: the result ends at another iteration,
/// or its best_x has another size than the strategy's dimension.
void CheckContinuation(const RunResult& previous, const Strategy& strategy);

/// One run: Start() records row 0, each Step() runs an iteration (Ask, evaluate, Tell, one history row),
/// Finish() completes the result. The observers are called at each step; the first stop ends the run.
class Loop {
 public:
  /// Sets up a run of strategy on f with ev. previous (optional) is the result of the run this one continues
  /// (after the strategy's LoadState): its history and counters are carried on. Throws std::invalid_argument
  /// if f's dimension is not the strategy's or previous fails CheckContinuation.
  Loop(Strategy& strategy, const Objective& f, Evaluator& ev, const LoopSettings& settings,
       const RunResult* previous = nullptr);

  /// Adds an observer (not owned; it must outlive the loop's use), called after those added before it.
  void Observe(Observer* observer) { observers_.push_back(observer); }
  /// Records row 0 unless the history has it, then calls OnStart; returns false if that stopped the run.
  bool Start();
  /// Runs one iteration (after Start()); returns false once the run has stopped (then does nothing more).
  bool Step();
  /// Completes the result (counters, final point, message), calls OnEnd, and returns the result.
  RunResult Finish();

  /// Returns the strategy.
  const Strategy& strategy() const { return strategy_; }
  /// Returns the objective.
  const Objective& objective() const { return f_; }
  /// Returns the result so far: counters, best, and the history (its last row is the newest).
  const RunResult& result() const { return result_; }
  /// Returns the settings.
  const LoopSettings& settings() const { return settings_; }
  /// Returns true if the run continues a previous result.
  bool continued() const { return continued_; }
  /// Returns true once a stop has ended the run.
  bool stopped() const { return stopped_; }
  /// Returns the wall-clock seconds since the start, those of the previous result included.
  double seconds() const;
  /// Brings the result's iterations, final point, final loss and time up to date (in place: a copy would
  /// cost the whole history), for a checkpoint; returns it.
  const RunResult& RefreshedResult() const;
  /// Evaluates a batch that the budget does not count (a probe); an objective's exception becomes a
  /// RunError carrying the result so far.
  void EvaluateUncounted(const CandidateBatch& batch, std::vector<double>* values) const;

 private:
  // Ends the run with stop if there is one; returns true if it did.
  bool Halt(std::optional<Stop> stop);
  // f at x outside the budget; an exception becomes a RunError.
  double Monitor(const Eigen::VectorXd& x) const;
  // Keeps (value, x) as the best if it is finite and below the best so far.
  void Consider(double value, const Eigen::VectorXd& x);
  // Finds the batch's best value and its first non-finite one; the latter stops the run under kStop.
  std::optional<Stop> Screen(const CandidateBatch& batch);
  // Appends row to the history and shows it to every observer.
  void Append(const IterationRecord& row);

  Strategy& strategy_;
  const Objective& f_;
  Evaluator& ev_;
  LoopSettings settings_;
  bool continued_;
  bool stopped_ = false;
  std::vector<Observer*> observers_;
  std::chrono::steady_clock::time_point start_;
  double seconds_offset_ = 0.0;
  mutable RunResult result_;  // mutable for RefreshedResult, which changes no counter a rule reads
  std::vector<double> values_;
  Eigen::VectorXd point_;
};

}  // namespace sges
