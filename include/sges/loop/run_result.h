// The result of a run: why it ended, its history rows, its best and final points, and their JSON.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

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
  kStagnation,       ///< The best value improved by no more than stagnation_tolerance over
                     ///< stagnation_iterations iterations.
  kStepTolerance,    ///< The iterate moved by less than step_tolerance in an iteration.
};

/// Returns the snake_case name of a termination ("budget_exhausted", ..., "step_tolerance"), "invalid
/// Termination (n)" for n outside the enumerators.
std::string ToString(Termination termination);
/// Returns true if the termination means the run failed (only kNonFiniteValue).
bool IsFailure(Termination termination);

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

/// Thrown by Minimize (and Loop) when the objective throws; carries where it happened and the history so far.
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

}  // namespace sges
