// The stop rules of a Loop, each an Observer that ends the run with its Termination.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <deque>

#include "sges/loop/observer.h"

namespace sges {

/// Stops before an iteration once the flag is true (kUserStopped), e.g. set from a signal handler.
class StopRequestRule : public Observer {
 public:
  /// Watches flag (not owned).
  explicit StopRequestRule(const std::atomic<bool>* flag) : flag_(flag) {}
  std::optional<Stop> BeforeIteration(const Loop& loop) override;

 private:
  const std::atomic<bool>* flag_;
};

/// Stops before an iteration once the strategy's StopReason() is not empty (kStrategyStopped).
class StrategyStopRule : public Observer {
 public:
  std::optional<Stop> BeforeIteration(const Loop& loop) override;
};

/// Stops before an iteration once max_iterations iterations are done (kMaxIterations).
class IterationLimit : public Observer {
 public:
  /// Takes the limit (>= 1).
  explicit IterationLimit(std::int64_t max_iterations) : max_iterations_(max_iterations) {}
  std::optional<Stop> BeforeIteration(const Loop& loop) override;

 private:
  std::int64_t max_iterations_;
};

/// Stops before an iteration once max_seconds have elapsed (kTimeLimit).
class TimeLimit : public Observer {
 public:
  /// Takes the limit in seconds (> 0).
  explicit TimeLimit(double max_seconds) : max_seconds_(max_seconds) {}
  std::optional<Stop> BeforeIteration(const Loop& loop) override;

 private:
  double max_seconds_;
};

/// Stops, without evaluating it, at a batch that would take the evaluations past the budget
/// (kBudgetExhausted).
class BudgetRule : public Observer {
 public:
  /// Takes the budget of evaluations (>= 1).
  explicit BudgetRule(std::int64_t max_evaluations) : max_evaluations_(max_evaluations) {}
  std::optional<Stop> OnAsk(const Loop& loop, const CandidateBatch& batch) override;

 private:
  std::int64_t max_evaluations_;
};

/// Under NonFinitePolicy::kStop with the loss recorded, stops at a NaN or infinite loss at the iterate
/// (kNonFiniteValue; a loss of -inf is no target reached): at row 0 of a run that starts, and after each
/// iteration.
class NonFiniteIterateRule : public Observer {
 public:
  std::optional<Stop> OnStart(const Loop& loop) override;
  std::optional<Stop> OnIteration(const Loop& loop) override;
};

/// Stops after an iteration whose finite loss is at or below the target (kTargetReached).
class TargetRule : public Observer {
 public:
  /// Takes the target value.
  explicit TargetRule(double target) : target_(target) {}
  std::optional<Stop> OnIteration(const Loop& loop) override;

 private:
  double target_;
};

/// Stops once the best value has improved by no more than tolerance over the last iterations iterations
/// (kStagnation), pycma's tolstagnation and tolfunhist in spirit. The window counts this run's iterations
/// (a resumed run starts it anew); a run that has no finite value yet has not improved either.
class StagnationRule : public Observer {
 public:
  /// Takes the window length (>= 1) and the improvement that counts (>= 0).
  StagnationRule(int iterations, double tolerance) : iterations_(iterations), tolerance_(tolerance) {}
  std::optional<Stop> OnStart(const Loop& loop) override;
  std::optional<Stop> OnIteration(const Loop& loop) override;

 private:
  int iterations_;
  double tolerance_;
  std::deque<double> best_;  // the best value at the start and after each iteration of the window
};

/// Stops after an iteration that moved the iterate by less than tolerance in Euclidean norm
/// (kStepTolerance), pycma's tolx for the mean.
class StepTolerance : public Observer {
 public:
  /// Takes the tolerance (> 0).
  explicit StepTolerance(double tolerance) : tolerance_(tolerance) {}
  std::optional<Stop> OnStart(const Loop& loop) override;
  std::optional<Stop> OnIteration(const Loop& loop) override;

 private:
  double tolerance_;
  Eigen::VectorXd last_;  // the iterate before the iteration
};

}  // namespace sges
