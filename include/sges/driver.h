// Minimize(): the convenience loop over Ask / Evaluate / Tell, with its options, history and result.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/objective.h"
#include "sges/strategy.h"

namespace sges {

/// Why a run ended.
enum class Termination {
  kNotRun,           ///< The loop has not ended yet.
  kBudgetExhausted,  ///< The next iteration would exceed max_evaluations.
  kMaxIterations,    ///< max_iterations iterations are done.
  kTargetReached,    ///< The loss reached target_value.
  kTimeLimit,        ///< max_seconds elapsed.
  kNonFiniteValue,   ///< NaN or infinity (policy kStop) at a candidate or the iterate, or an overflowing
                     ///< update.
  kUserStopped,      ///< The iteration callback asked to stop.
  kStrategyStopped,  ///< The strategy's StopReason() was not empty (e.g. CMA-ES's max_condition); the
                     ///< message gives it. A finished run, not a failure.
};

/// Returns the snake_case name of a termination ("budget_exhausted", ..., "strategy_stopped"), "invalid
/// Termination (n)" for n outside the enumerators.
std::string ToString(Termination termination);
/// Returns true if the termination means the run failed (only kNonFiniteValue).
bool IsFailure(Termination termination);

/// What to do when the objective returns NaN or infinity.
enum class NonFinitePolicy {
  kStop,      ///< End the run with kNonFiniteValue, naming the iteration and evaluation.
  kSkipPair,  ///< Leave the pair (or sample) out of the update and go on.
};

/// One row of the per-iteration history (row 0 is the starting point).
struct IterationRecord {
  std::int64_t iteration = 0;    ///< Completed iterations.
  std::int64_t evaluations = 0;  ///< Objective evaluations spent so far (monitoring evaluations excluded).
  double loss = std::numeric_limits<double>::quiet_NaN();  ///< f at the iterate (not counted in evaluations).
  double alpha = std::numeric_limits<double>::quiet_NaN();  ///< The strategy's alpha after the iteration.
  double subspace_fraction = std::numeric_limits<double>::quiet_NaN();  ///< Share of subspace directions.
  double cosine = std::numeric_limits<double>::quiet_NaN();    ///< cos(estimate, true gradient), if known.
  double variance = std::numeric_limits<double>::quiet_NaN();  ///< Estimator variance (probe), if measured.
  double seconds = 0.0;                                        ///< Wall-clock seconds since the start.

  /// Returns true if every field is equal, seconds excepted (for reproducibility checks).
  bool SameAs(const IterationRecord& other) const;
};

struct RunResult;

/// Options of the loop.
struct RunOptions {
  std::int64_t max_evaluations = 100'000;  ///< Evaluation budget; a batch that would exceed it is not run.
  std::int64_t max_iterations = 0;         ///< Iteration limit; 0 means none.
  double target_value = -std::numeric_limits<double>::infinity();  ///< Stop once loss <= this.
  double max_seconds = 0.0;                                        ///< Wall-clock limit; 0 means none.
  NonFinitePolicy non_finite = NonFinitePolicy::kStop;             ///< What a NaN or infinite value does.
  bool record_loss = true;   ///< Evaluate f at the iterate after every iteration.
  int variance_repeats = 0;  ///< R > 1 measures the estimator variance from R estimates.
  int variance_every = 1;    ///< Measure the variance every this many iterations.
  /// Called with every row as it joins the history (row 0 of a run that starts, then one per iteration),
  /// before on_iteration: where a front end appends it to a file.
  std::function<void(const IterationRecord&)> on_row;
  /// Called after every iteration with the new row; returning false stops the run (kUserStopped).
  std::function<bool(const IterationRecord&, const Strategy&)> on_iteration;
  /// When set and true at the start of an iteration, the run stops (kUserStopped), e.g. from a signal.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Call on_checkpoint every this many iterations (0: only when the run ends).
  int checkpoint_every = 0;
  /// Called with the result so far and the strategy, every checkpoint_every iterations and at the end.
  std::function<void(const RunResult&, const Strategy&)> on_checkpoint;

  /// Returns true if usable; otherwise writes the offending field and value to why.
  bool IsValid(std::string* why) const;
};

/// What a run produced.
struct RunResult {
  Termination termination = Termination::kNotRun;  ///< Why the run ended.
  std::string message;                             ///< A sentence about the end, naming the details.
  Eigen::VectorXd best_x;                          ///< The best point evaluated (candidates and iterates).
  double best_value = std::numeric_limits<double>::infinity();   ///< f(best_x).
  Eigen::VectorXd final_x;                                       ///< The iterate at the end.
  double final_loss = std::numeric_limits<double>::quiet_NaN();  ///< f(final_x), if recorded.
  std::int64_t evaluations = 0;                                  ///< Evaluations spent.
  std::int64_t iterations = 0;                                   ///< Iterations completed.
  double seconds = 0.0;                                          ///< Wall-clock time.
  std::vector<IterationRecord> history;                          ///< One row per iteration, row 0 the start.

  /// Returns a one-line summary.
  std::string BriefReport() const;
};

/// Writes a result (history included) as JSON, every double exact.
nlohmann::json ToJson(const RunResult& result);
/// Writes a result without its history, for a checkpoint whose history is kept in a file of its own: its
/// size does not grow with the run.
nlohmann::json ToJsonWithoutHistory(const RunResult& result);
/// Reads what ToJson wrote; throws std::invalid_argument naming a missing or malformed field, or a negative
/// count, a time, a best_x size, history rows or a best that no run produces.
RunResult RunResultFromJson(const nlohmann::json& doc);
/// Reads what ToJsonWithoutHistory wrote, with the history that was kept apart; checks them together as
/// RunResultFromJson does.
RunResult RunResultFromJson(const nlohmann::json& doc, std::vector<IterationRecord> history);

/// Thrown by Minimize when the objective throws; carries where it happened and the history so far.
class RunError : public std::runtime_error {
 public:
  /// Records the iteration, the evaluation number (1-based) and the partial result.
  RunError(const std::string& what, std::int64_t iteration, std::int64_t evaluation, RunResult partial);
  /// Returns the iteration during which the objective threw.
  std::int64_t iteration() const { return iteration_; }
  /// Returns the 1-based number of the evaluation that threw.
  std::int64_t evaluation() const { return evaluation_; }
  /// Returns the result up to the last completed iteration.
  const RunResult& result() const { return *partial_; }

 private:
  std::int64_t iteration_;
  std::int64_t evaluation_;
  std::shared_ptr<RunResult> partial_;
};

/// Throws std::invalid_argument if strategy cannot continue previous: the result ends at another iteration,
/// or its best_x has another size than the strategy's dimension.
void CheckContinuation(const RunResult& previous, const Strategy& strategy);

/// Runs strategy on f with ev until a stop rule fires. previous (optional) is the result of the run this
/// one continues (after the strategy's LoadState): its history and counters are carried on, and it must pass
/// CheckContinuation (std::invalid_argument otherwise).
RunResult Minimize(Strategy& strategy, const Objective& f, Evaluator& ev, const RunOptions& options,
                   const RunResult* previous = nullptr);

/// Minimises f from x0 with SGES on threads workers.
RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const SgesOptions& options,
                   const RunOptions& run = {}, int threads = 1);

/// Minimises f from x0 with Vanilla ES on threads workers.
RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const VanillaEsOptions& options,
                   const RunOptions& run = {}, int threads = 1);

/// Minimises f from x0 with Guided ES on threads workers.
RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const GuidedEsOptions& options,
                   const RunOptions& run = {}, int threads = 1);

/// Minimises f from x0 with ASEBO on threads workers.
RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const AseboOptions& options,
                   const RunOptions& run = {}, int threads = 1);

}  // namespace sges
