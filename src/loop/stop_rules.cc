#include "sges/loop/stop_rules.h"

#include <cmath>
#include <string>

#include "sges/core/format.h"
#include "sges/loop/loop.h"

namespace sges {

std::optional<Stop> StopRequestRule::BeforeIteration(const Loop& loop) {
  if (!flag_ || !flag_->load()) return std::nullopt;
  return Stop{Termination::kUserStopped,
              "stopped on request after " + Str(loop.strategy().iteration()) + " iterations"};
}

std::optional<Stop> StrategyStopRule::BeforeIteration(const Loop& loop) {
  std::string reason = loop.strategy().StopReason();
  if (reason.empty()) return std::nullopt;
  return Stop{Termination::kStrategyStopped, std::move(reason)};
}

std::optional<Stop> IterationLimit::BeforeIteration(const Loop& loop) {
  if (loop.strategy().iteration() < max_iterations_) return std::nullopt;
  return Stop{Termination::kMaxIterations, ""};
}

std::optional<Stop> TimeLimit::BeforeIteration(const Loop& loop) {
  if (loop.seconds() < max_seconds_) return std::nullopt;
  return Stop{Termination::kTimeLimit, ""};
}

std::optional<Stop> BudgetRule::OnAsk(const Loop& loop, const CandidateBatch& batch) {
  if (loop.result().evaluations + batch.size() <= max_evaluations_) return std::nullopt;
  return Stop{Termination::kBudgetExhausted, ""};
}

namespace {

std::optional<Stop> NonFiniteAtIterate(const Loop& loop) {
  const double loss = loop.result().history.back().loss;
  if (std::isfinite(loss) || !loop.settings().record_loss ||
      loop.settings().non_finite != NonFinitePolicy::kStop)
    return std::nullopt;
  return Stop{Termination::kNonFiniteValue, "objective returned " + Str(loss) +
                                                " at the iterate after iteration " +
                                                Str(loop.strategy().iteration())};
}

}  // namespace

std::optional<Stop> NonFiniteIterateRule::OnStart(const Loop& loop) {
  // A continued run's row 0 was checked when it was recorded.
  return loop.continued() ? std::nullopt : NonFiniteAtIterate(loop);
}

std::optional<Stop> NonFiniteIterateRule::OnIteration(const Loop& loop) { return NonFiniteAtIterate(loop); }

std::optional<Stop> TargetRule::OnIteration(const Loop& loop) {
  const double loss = loop.result().history.back().loss;
  if (!(std::isfinite(loss) && loss <= target_)) return std::nullopt;
  return Stop{Termination::kTargetReached, ""};
}

std::optional<Stop> StagnationRule::OnStart(const Loop& loop) {
  best_.assign(1, loop.result().best_value);
  return std::nullopt;
}

std::optional<Stop> StagnationRule::OnIteration(const Loop& loop) {
  best_.push_back(loop.result().best_value);
  if (best_.size() > static_cast<std::size_t>(iterations_) + 1) best_.pop_front();
  if (best_.size() <= static_cast<std::size_t>(iterations_)) return std::nullopt;
  const double before = best_.front(), now = best_.back();
  if (before - now > tolerance_) return std::nullopt;  // NaN (no finite value yet) is no improvement
  return Stop{Termination::kStagnation,
              "the best value went from " + Str(before) + " to " + Str(now) + " over the last " +
                  Str(iterations_) +
                  " iterations, an improvement of no more than stagnation_tolerance "
                  "= " +
                  Str(tolerance_)};
}

std::optional<Stop> StepTolerance::OnStart(const Loop& loop) {
  last_ = loop.strategy().current();
  return std::nullopt;
}

std::optional<Stop> StepTolerance::OnIteration(const Loop& loop) {
  const Eigen::VectorXd& x = loop.strategy().current();
  const double step = (x - last_).norm();
  last_ = x;
  if (!(step < tolerance_)) return std::nullopt;
  return Stop{Termination::kStepTolerance, "iteration " + Str(loop.strategy().iteration() - 1) +
                                               " moved the iterate by " + Str(step) +
                                               ", below step_tolerance = " + Str(tolerance_)};
}

}  // namespace sges
