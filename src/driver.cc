#include "sges/driver.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "sges/cmaes/restarting_cmaes.h"
#include "sges/core/format.h"
#include "sges/loop/callbacks.h"
#include "sges/loop/probes.h"
#include "sges/loop/stop_rules.h"

namespace sges {

bool RunOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_evaluations < 1) return fail("max_evaluations = " + Str(max_evaluations) + " must be >= 1");
  if (max_iterations < 0) return fail("max_iterations = " + Str(max_iterations) + " must be >= 0");
  if (!(max_seconds >= 0.0)) return fail("max_seconds = " + Str(max_seconds) + " must be >= 0");
  if (variance_repeats < 0 || variance_repeats == 1) {
    return fail("variance_repeats = " + Str(variance_repeats) + " must be 0 (off) or >= 2");
  }
  if (variance_every < 1) return fail("variance_every = " + Str(variance_every) + " must be >= 1");
  if (checkpoint_every < 0) return fail("checkpoint_every = " + Str(checkpoint_every) + " must be >= 0");
  if (stagnation_iterations < 0) {
    return fail("stagnation_iterations = " + Str(stagnation_iterations) + " must be >= 0 (0: off)");
  }
  if (!(stagnation_tolerance >= 0.0) || !std::isfinite(stagnation_tolerance)) {
    return fail("stagnation_tolerance = " + Str(stagnation_tolerance) + " must be a finite number >= 0");
  }
  if (!(step_tolerance >= 0.0) || !std::isfinite(step_tolerance)) {
    return fail("step_tolerance = " + Str(step_tolerance) + " must be a finite number >= 0 (0: off)");
  }
  for (std::size_t i = 0; i < observers.size(); ++i) {
    if (!observers[i]) return fail("observers[" + Str(static_cast<std::int64_t>(i)) + "] is null");
  }
  if (non_finite != NonFinitePolicy::kStop && non_finite != NonFinitePolicy::kSkip) {
    return fail("non_finite = " + Str(static_cast<int>(non_finite)) +
                " is not a NonFinitePolicy (stop or skip)");
  }
  return true;
}

namespace {

// The observers that options ask for, in the order RunOptions documents.
class StandardObservers {
 public:
  StandardObservers(const RunOptions& o, Strategy* strategy) {
    if (o.stop_requested) Own<StopRequestRule>(o.stop_requested);
    Own<StrategyStopRule>();  // before the limits: a strategy that cannot go on ends the run for good
    if (o.max_iterations > 0) Own<IterationLimit>(o.max_iterations);
    if (o.max_seconds > 0.0) Own<TimeLimit>(o.max_seconds);
    if (o.variance_repeats >= 2) Own<VarianceProbe>(strategy, o.variance_repeats, o.variance_every);
    Own<CosineMonitor>();
    Own<BudgetRule>(o.max_evaluations);
    if (o.on_row) Own<RowCallback>(o.on_row);
    if (o.on_iteration) Own<IterationCallback>(o.on_iteration);
    Own<NonFiniteIterateRule>();
    Own<TargetRule>(o.target_value);
    if (o.stagnation_iterations > 0) Own<StagnationRule>(o.stagnation_iterations, o.stagnation_tolerance);
    if (o.step_tolerance > 0.0) Own<StepTolerance>(o.step_tolerance);
    list_.insert(list_.end(), o.observers.begin(), o.observers.end());
    if (o.on_checkpoint) Own<Checkpointer>(o.checkpoint_every, o.on_checkpoint);
  }
  const std::vector<Observer*>& list() const { return list_; }

 private:
  template <typename T, typename... Args>
  void Own(Args&&... args) {
    owned_.push_back(std::make_unique<T>(std::forward<Args>(args)...));
    list_.push_back(owned_.back().get());
  }
  std::vector<std::unique_ptr<Observer>> owned_;
  std::vector<Observer*> list_;
};

}  // namespace

RunResult Minimize(Strategy& strategy, const Objective& f, Evaluator& ev, const RunOptions& options,
                   const RunResult* previous) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("RunOptions: " + why);
  Loop loop(strategy, f, ev, {options.non_finite, options.record_loss}, previous);
  const StandardObservers observers(options, &strategy);
  for (Observer* o : observers.list()) loop.Observe(o);
  if (loop.Start()) {
    while (loop.Step()) {
    }
  }
  return loop.Finish();
}

RunResult Minimize(const Objective& f, std::unique_ptr<Strategy> strategy, const RunOptions& run,
                   int threads) {
  if (!strategy) throw std::invalid_argument("Minimize: strategy is null");
  std::unique_ptr<Evaluator> ev = MakeEvaluator(threads);
  return Minimize(*strategy, f, *ev, run);
}

std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const SgesOptions& options) {
  return MakeSges(x0, options);
}
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const VanillaEsOptions& options) {
  return MakeVanillaEs(x0, options);
}
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const GuidedEsOptions& options) {
  return MakeGuidedEs(x0, options);
}
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const AseboOptions& options) {
  return MakeAsebo(x0, options);
}
std::unique_ptr<Strategy> MakeStrategyFor(const Eigen::VectorXd& x0, const CmaesOptions& options) {
  return MakeCmaes(x0, options);
}

void CheckStartSize(const Objective& f, const Eigen::VectorXd& x0) {
  if (x0.size() != f.dimension()) {
    throw std::invalid_argument("x0 has size " + Str(static_cast<int>(x0.size())) + " but the objective '" +
                                f.name() + "' has dimension " + Str(f.dimension()));
  }
}

}  // namespace sges
