#include "sges/loop/loop.h"

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "sges/core/format.h"

namespace sges {

void CheckContinuation(const RunResult& previous, const Strategy& strategy) {
  if (previous.iterations != strategy.iteration()) {
    throw std::invalid_argument("the result ends at iteration " + Str(previous.iterations) +
                                ", the strategy's state at iteration " + Str(strategy.iteration()));
  }
  if (previous.best_x.size() != 0 && previous.best_x.size() != strategy.dimension()) {
    throw std::invalid_argument("the result's best_x has " +
                                Str(static_cast<std::int64_t>(previous.best_x.size())) +
                                " entries, the strategy's dimension is " + Str(strategy.dimension()));
  }
}

namespace {

// Evaluates every candidate of batch; turns an objective's exception into a RunError.
void EvaluateBatch(const Objective& f, Evaluator& ev, const CandidateBatch& batch,
                   std::vector<double>* values, std::int64_t evaluations, const RunResult& so_far) {
  values->resize(static_cast<size_t>(batch.size()));
  try {
    ev.Evaluate(f, batch, *values);
  } catch (const CandidateError& e) {
    RunResult partial = so_far;
    throw RunError("objective threw at iteration " + Str(static_cast<std::int64_t>(batch.iteration)) +
                       ", evaluation " + Str(evaluations + e.candidate() + 1) + " (" + e.what() + ")",
                   static_cast<std::int64_t>(batch.iteration), evaluations + e.candidate() + 1,
                   std::move(partial));
  }
}

}  // namespace

Loop::Loop(Strategy& strategy, const Objective& f, Evaluator& ev, const LoopSettings& settings,
           const RunResult* previous)
    : strategy_(strategy), f_(f), ev_(ev), settings_(settings), continued_(previous != nullptr) {
  if (f.dimension() != strategy.dimension()) {
    throw std::invalid_argument("x0 has size " + Str(strategy.dimension()) + " but the objective '" +
                                f.name() + "' has dimension " + Str(f.dimension()));
  }
  ev_.ResetClones();  // the objective may be a new one at the address of the last run's, or changed since
  start_ = std::chrono::steady_clock::now();
  if (previous) {
    CheckContinuation(*previous, strategy);
    result_ = *previous;
    result_.termination = Termination::kNotRun;
    result_.message.clear();
    seconds_offset_ = previous->seconds;
  }
  point_.resize(f.dimension());
}

double Loop::seconds() const {
  return seconds_offset_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

const RunResult& Loop::RefreshedResult() const {
  result_.iterations = strategy_.iteration();
  result_.final_x = strategy_.current();
  result_.final_loss = result_.history.back().loss;
  result_.seconds = seconds();
  return result_;
}

void Loop::EvaluateUncounted(const CandidateBatch& batch, std::vector<double>* values) const {
  EvaluateBatch(f_, ev_, batch, values, result_.evaluations, result_);
}

double Loop::Monitor(const Eigen::VectorXd& x) const {
  const std::int64_t t = strategy_.iteration();
  try {
    return f_.Evaluate(x, EvalKey{static_cast<std::uint64_t>(t), UINT32_MAX, UINT32_MAX});
  } catch (const std::exception& e) {
    throw RunError(
        "objective threw while evaluating the iterate at iteration " + Str(t) + " (" + e.what() + ")", t,
        result_.evaluations + 1, result_);
  } catch (...) {
    throw RunError(
        "objective threw while evaluating the iterate at iteration " + Str(t) + " (unknown exception)", t,
        result_.evaluations + 1, result_);
  }
}

void Loop::Consider(double value, const Eigen::VectorXd& x) {
  if (std::isfinite(value) && value < result_.best_value) {
    result_.best_value = value;
    result_.best_x = x;
  }
}

bool Loop::Halt(std::optional<Stop> stop) {
  if (!stop) return false;
  result_.termination = stop->termination;
  result_.message = std::move(stop->message);
  stopped_ = true;
  return true;
}

void Loop::Append(const IterationRecord& row) {
  result_.history.push_back(row);
  result_.iterations = strategy_.iteration();
  for (Observer* o : observers_) o->OnRow(*this, result_.history.back());
}

bool Loop::Start() {
  if (result_.history.empty()) {
    result_.iterations = strategy_.iteration();  // what a RunError's partial result reports
    IterationRecord row;
    row.iteration = strategy_.iteration();
    row.alpha = strategy_.info().alpha;
    if (settings_.record_loss) row.loss = Monitor(strategy_.current());
    Consider(row.loss, strategy_.current());
    Append(row);
  }
  for (Observer* o : observers_) {
    if (Halt(o->OnStart(*this))) return false;
  }
  return true;
}

std::optional<Stop> Loop::Screen(const CandidateBatch& batch) {
  int bad = -1, best_j = -1;
  for (int j = 0; j < batch.size(); ++j) {
    if (!std::isfinite(values_[j])) {
      if (bad < 0) bad = j;
    } else if (best_j < 0 || values_[j] < values_[best_j]) {
      best_j = j;
    }
  }
  if (bad >= 0 && settings_.non_finite == NonFinitePolicy::kStop) {
    Stop stop{Termination::kNonFiniteValue,
              "objective returned " + Str(values_[bad]) + " at iteration " + Str(strategy_.iteration()) +
                  ", evaluation " + Str(result_.evaluations + bad + 1) + " (candidate " + Str(bad) + ")"};
    result_.evaluations += batch.size();
    return stop;
  }
  if (best_j >= 0 && values_[best_j] < result_.best_value) {
    batch.Point(best_j, point_);
    Consider(values_[best_j], point_);
  }
  result_.evaluations += batch.size();
  return std::nullopt;
}

bool Loop::Step() {
  if (stopped_) return false;
  for (Observer* o : observers_) {
    if (Halt(o->BeforeIteration(*this))) return false;
  }
  const std::int64_t t = strategy_.iteration();
  const CandidateBatch& batch = strategy_.Ask();
  for (Observer* o : observers_) {
    if (Halt(o->OnAsk(*this, batch))) return false;
  }
  EvaluateBatch(f_, ev_, batch, &values_, result_.evaluations, result_);
  if (Halt(Screen(batch))) return false;
  for (Observer* o : observers_) o->OnValues(*this, batch, values_);
  try {
    strategy_.Tell(values_);
  } catch (const NonFiniteUpdate& e) {
    return !Halt(Stop{Termination::kNonFiniteValue,
                      std::string(e.what()) + " (the iterate is that of iteration " + Str(t) + ")"});
  }
  IterationRecord row;
  row.iteration = strategy_.iteration();
  row.evaluations = result_.evaluations;
  const StrategyInfo info = strategy_.info();
  row.alpha = info.alpha;
  row.subspace_fraction = info.subspace_fraction;
  for (Observer* o : observers_) o->Fill(*this, &row);
  if (settings_.record_loss) {
    row.loss = Monitor(strategy_.current());
    Consider(row.loss, strategy_.current());
  }
  row.seconds = seconds();
  Append(row);
  for (Observer* o : observers_) {
    if (Halt(o->OnIteration(*this))) return false;
  }
  return true;
}

RunResult Loop::Finish() {
  result_.iterations = strategy_.iteration();
  result_.final_x = strategy_.current();
  result_.final_loss = result_.history.back().loss;
  result_.seconds = seconds();
  if (result_.message.empty()) {
    result_.message = std::string(ToString(result_.termination)) + " after " + Str(result_.iterations) +
                      " iterations and " + Str(result_.evaluations) + " evaluations";
  }
  stopped_ = true;
  for (Observer* o : observers_) o->OnEnd(*this);
  return std::move(result_);
}

}  // namespace sges
