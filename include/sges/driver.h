// Minimize(): a run of one strategy on one objective on the Loop, with the standard observers that
// RunOptions configures (stop rules, probes, callbacks).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes_options.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/loop/loop.h"
#include "sges/loop/observer.h"
#include "sges/loop/run_result.h"
#include "sges/objective.h"
#include "sges/strategy.h"

namespace sges {

/// Options of Minimize: the loop's settings and the standard observers they add, in this order: the stop
/// request, the strategy's stop, the iteration and time limits, the variance probe, the cosine monitor, the
/// budget, on_row, on_iteration, the non-finite loss, the target, stagnation, the step tolerance, the
/// observers given, and the checkpointer last.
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

  /// Stop once the best value improved by no more than stagnation_tolerance over this many iterations (0:
  /// off).
  int stagnation_iterations = 0;
  double stagnation_tolerance = 0.0;  ///< The improvement that counts as one, with stagnation_iterations.
  double step_tolerance = 0.0;  ///< Stop once an iteration moves the iterate by less than this (0: off).
  /// More observers (not owned), called after the standard ones and before the checkpointer.
  std::vector<Observer*> observers;

  /// Returns true if usable; otherwise writes the offending field and value to why.
  bool IsValid(std::string* why) const;
};

/// Runs strategy on f with ev until a stop rule fires. previous (optional) is the result of the run this
/// one continues (after the strategy's LoadState): its history and counters are carried on, and it must pass
/// CheckContinuation (std::invalid_argument otherwise).
RunResult Minimize(Strategy& strategy, const Objective& f, Evaluator& ev, const RunOptions& options,
                   const RunResult* previous = nullptr);

/// Minimises f with a strategy as a factory builds it (MakeSges(x0, o), std::make_unique<SepCmaes>(x0, o),
/// ...) on threads workers.
RunResult Minimize(const Objective& f, std::unique_ptr<Strategy> strategy, const RunOptions& run = {},
                   int threads = 1);

/// Builds SGES at x0 (MakeSges), for the convenience Minimize.
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const SgesOptions& options);
/// Builds Vanilla ES at x0 (MakeVanillaEs), for the convenience Minimize.
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const VanillaEsOptions& options);
/// Builds Guided ES at x0 (MakeGuidedEs), for the convenience Minimize.
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const GuidedEsOptions& options);
/// Builds ASEBO at x0 (MakeAsebo), for the convenience Minimize.
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const AseboOptions& options);
/// Builds CMA-ES (full covariance) at x0 (MakeCmaes: with restarts if the options ask for them), for the
/// convenience Minimize; sep-CMA-ES goes through the factory form.
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const CmaesOptions& options);

/// Throws std::invalid_argument naming both sizes if x0's size is not f's dimension.
void CheckStartSize(const Objective& f, const Eigen::VectorXd& x0);

/// Minimises f from x0 with the strategy that options describe (SgesOptions, VanillaEsOptions,
/// GuidedEsOptions, AseboOptions or CmaesOptions: any that MakeStrategyFor takes) on threads workers.
template <typename StrategyOptions>
requires requires(const Eigen::VectorXd& x0, const StrategyOptions& options) { MakeStrategyFor(x0, options); }
RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const StrategyOptions& options,
                   const RunOptions& run = {}, int threads = 1) {
  CheckStartSize(f, x0);  // before the options' checks, as a wrong-sized x0 is the plainer mistake
  return Minimize(f, MakeStrategyFor(x0, options), run, threads);
}

}  // namespace sges
