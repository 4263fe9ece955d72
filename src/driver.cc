#include "sges/driver.h"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sges/core/binary_exponent.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges {

std::string ToString(Termination termination) {
  switch (termination) {
    case Termination::kNotRun:
      return "not_run";
    case Termination::kBudgetExhausted:
      return "budget_exhausted";
    case Termination::kMaxIterations:
      return "max_iterations";
    case Termination::kTargetReached:
      return "target_reached";
    case Termination::kTimeLimit:
      return "time_limit";
    case Termination::kNonFiniteValue:
      return "non_finite_value";
    case Termination::kUserStopped:
      return "user_stopped";
    case Termination::kStrategyStopped:
      return "strategy_stopped";
  }
  return InvalidEnumName("Termination", static_cast<int>(termination));
}

bool IsFailure(Termination termination) { return termination == Termination::kNonFiniteValue; }

namespace {
bool SameDouble(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
}  // namespace

bool IterationRecord::SameAs(const IterationRecord& o) const {
  return iteration == o.iteration && evaluations == o.evaluations && SameDouble(loss, o.loss) &&
         SameDouble(alpha, o.alpha) && SameDouble(subspace_fraction, o.subspace_fraction) &&
         SameDouble(cosine, o.cosine) && SameDouble(variance, o.variance);
}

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
  if (non_finite != NonFinitePolicy::kStop && non_finite != NonFinitePolicy::kSkipPair) {
    return fail("non_finite = " + Str(static_cast<int>(non_finite)) +
                " is not a NonFinitePolicy (stop or skip)");
  }
  return true;
}

std::string RunResult::BriefReport() const {
  std::ostringstream os;
  os << "termination=" << ToString(termination) << " iterations=" << iterations
     << " evaluations=" << evaluations << " final_loss=" << Str(final_loss)
     << " best_value=" << Str(best_value) << " seconds=" << seconds;
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

RunError::RunError(const std::string& what, std::int64_t iteration, std::int64_t evaluation,
                   RunResult partial)
    : std::runtime_error(what),
      iteration_(iteration),
      evaluation_(evaluation),
      partial_(std::make_shared<RunResult>(std::move(partial))) {}

namespace {

using Clock = std::chrono::steady_clock;

// The cosine of the angle between a and b; NaN if either is zero or has a non-finite entry.
double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double na = a.norm(), nb = b.norm();
  if (na > 0.0 && nb > 0.0) {
    const double cosine = a.dot(b) / (na * nb);
    if (std::isfinite(cosine)) return cosine;
  }
  // The norms or the dot product left double's range (a gradient of 1e160 at n = 1000, or of 1e-170): each
  // vector scaled by the power of two that brings its largest entry to [1/2, 1), which is exact. Only then,
  // so that ordinary runs keep their history bit for bit.
  const int ea = LargestEntryExponent(a), eb = LargestEntryExponent(b);
  if (!a.allFinite() || !b.allFinite() || ea == kZeroVectorExponent || eb == kZeroVectorExponent)
    return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd sa = a.unaryExpr([ea](double x) { return std::ldexp(x, -ea); });
  const Eigen::VectorXd sb = b.unaryExpr([eb](double x) { return std::ldexp(x, -eb); });
  return sa.dot(sb) / (sa.norm() * sb.norm());
}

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

RunResult Minimize(Strategy& strategy, const Objective& f, Evaluator& ev, const RunOptions& options,
                   const RunResult* previous) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("RunOptions: " + why);
  if (f.dimension() != strategy.dimension()) {
    throw std::invalid_argument("x0 has size " + Str(strategy.dimension()) + " but the objective '" +
                                f.name() + "' has dimension " + Str(f.dimension()));
  }
  ev.ResetClones();  // the objective may be a new one at the address of the last run's, or changed since
  const auto start = Clock::now();
  RunResult result;
  double seconds_offset = 0.0;
  if (previous) {
    result = *previous;
    result.termination = Termination::kNotRun;
    result.message.clear();
    seconds_offset = previous->seconds;
  }
  auto elapsed = [&] { return seconds_offset + std::chrono::duration<double>(Clock::now() - start).count(); };
  auto monitor = [&](const Eigen::VectorXd& x) {
    try {
      return f.Evaluate(x, EvalKey{static_cast<std::uint64_t>(strategy.iteration()), UINT32_MAX, UINT32_MAX});
    } catch (const std::exception& e) {
      throw RunError(std::string("objective threw while evaluating the iterate at iteration ") +
                         Str(strategy.iteration()) + " (" + e.what() + ")",
                     strategy.iteration(), result.evaluations + 1, result);
    } catch (...) {
      throw RunError("objective threw while evaluating the iterate at iteration " +
                         Str(strategy.iteration()) + " (unknown exception)",
                     strategy.iteration(), result.evaluations + 1, result);
    }
  };
  // Under kStop a non-finite loss at the iterate ends the run (a loss of -inf is no target reached).
  auto stops_at_iterate = [&](double loss) {
    if (std::isfinite(loss) || !options.record_loss || options.non_finite != NonFinitePolicy::kStop)
      return false;
    result.termination = Termination::kNonFiniteValue;
    result.message =
        "objective returned " + Str(loss) + " at the iterate after iteration " + Str(strategy.iteration());
    return true;
  };
  auto consider = [&](double value, const Eigen::VectorXd& x) {
    if (std::isfinite(value) && value < result.best_value) {
      result.best_value = value;
      result.best_x = x;
    }
  };

  if (previous) CheckContinuation(*previous, strategy);
  if (result.history.empty()) {
    result.iterations = strategy.iteration();  // what a RunError's partial result reports
    IterationRecord row;
    row.iteration = strategy.iteration();
    row.alpha = strategy.info().alpha;
    if (options.record_loss) row.loss = monitor(strategy.current());
    consider(row.loss, strategy.current());
    result.history.push_back(row);
    if (options.on_row) options.on_row(row);
  }
  bool stopped = result.history.size() == 1 && !previous && stops_at_iterate(result.history.back().loss);

  const bool has_gradient = f.has_gradient();
  Eigen::VectorXd true_grad(has_gradient ? f.dimension() : 0);
  Eigen::VectorXd point(f.dimension());
  std::vector<double> values, probe_values;
  std::vector<Eigen::VectorXd> probes;

  // The result so far, updated in place for a checkpoint (a copy would cost the whole history each time).
  auto update_so_far = [&] {
    result.iterations = strategy.iteration();
    result.final_x = strategy.current();
    result.final_loss = result.history.back().loss;
    result.seconds = elapsed();
  };
  while (!stopped) {
    if (options.stop_requested && options.stop_requested->load()) {
      result.termination = Termination::kUserStopped;
      result.message = "stopped on request after " + Str(strategy.iteration()) + " iterations";
      break;
    }
    // Before the limits: a strategy that cannot go on ends the run for good, whatever budget is left.
    if (std::string reason = strategy.StopReason(); !reason.empty()) {
      result.termination = Termination::kStrategyStopped;
      result.message = std::move(reason);
      break;
    }
    if (options.max_iterations > 0 && strategy.iteration() >= options.max_iterations) {
      result.termination = Termination::kMaxIterations;
      break;
    }
    if (options.max_seconds > 0.0 && elapsed() >= options.max_seconds) {
      result.termination = Termination::kTimeLimit;
      break;
    }
    const std::int64_t t = strategy.iteration();
    double variance = std::numeric_limits<double>::quiet_NaN();
    if (options.variance_repeats >= 2 && strategy.has_estimator() && t % options.variance_every == 0) {
      probes.clear();
      for (int r = 0; r < options.variance_repeats; ++r) {
        const CandidateBatch& probe = strategy.AskProbe(r);
        EvaluateBatch(f, ev, probe, &probe_values, result.evaluations, result);
        probes.push_back(strategy.ProbeEstimate(probe_values));
      }
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(f.dimension());
      for (const auto& g : probes) mean += g;
      mean /= static_cast<double>(probes.size());
      double sum = 0.0;
      for (const auto& g : probes) sum += (g - mean).squaredNorm();
      variance = sum / static_cast<double>(probes.size() - 1);
    }
    if (has_gradient) {
      try {
        f.Gradient(strategy.current(), true_grad);
      } catch (const std::exception& e) {
        throw RunError("objective's gradient threw at iteration " + Str(t) + " (" + e.what() + ")", t,
                       result.evaluations, result);
      }
    }

    const CandidateBatch& batch = strategy.Ask();
    if (result.evaluations + batch.size() > options.max_evaluations) {
      result.termination = Termination::kBudgetExhausted;
      break;
    }
    EvaluateBatch(f, ev, batch, &values, result.evaluations, result);
    int bad = -1, best_j = -1;
    for (int j = 0; j < batch.size(); ++j) {
      if (!std::isfinite(values[j])) {
        if (bad < 0) bad = j;
      } else if (best_j < 0 || values[j] < values[best_j]) {
        best_j = j;
      }
    }
    if (bad >= 0 && options.non_finite == NonFinitePolicy::kStop) {
      result.termination = Termination::kNonFiniteValue;
      result.message = "objective returned " + Str(values[bad]) + " at iteration " + Str(t) +
                       ", evaluation " + Str(result.evaluations + bad + 1) + " (candidate " + Str(bad) + ")";
      result.evaluations += batch.size();
      break;
    }
    if (best_j >= 0 && values[best_j] < result.best_value) {
      batch.Point(best_j, point);
      consider(values[best_j], point);
    }
    result.evaluations += batch.size();
    try {
      strategy.Tell(values);
    } catch (const NonFiniteUpdate& e) {
      result.termination = Termination::kNonFiniteValue;
      result.message = std::string(e.what()) + " (the iterate is that of iteration " + Str(t) + ")";
      break;
    }

    IterationRecord row;
    row.iteration = strategy.iteration();
    row.evaluations = result.evaluations;
    const StrategyInfo info = strategy.info();
    row.alpha = info.alpha;
    row.subspace_fraction = info.subspace_fraction;
    if (has_gradient && info.estimate) row.cosine = Cosine(*info.estimate, true_grad);
    row.variance = variance;
    if (options.record_loss) {
      row.loss = monitor(strategy.current());
      consider(row.loss, strategy.current());
    }
    row.seconds = elapsed();
    result.history.push_back(row);
    result.iterations = strategy.iteration();
    if (options.on_row) options.on_row(row);
    if (options.on_iteration && !options.on_iteration(row, strategy)) {
      result.termination = Termination::kUserStopped;
      break;
    }
    if (stops_at_iterate(row.loss)) break;
    if (std::isfinite(row.loss) && row.loss <= options.target_value) {
      result.termination = Termination::kTargetReached;
      break;
    }
    if (options.on_checkpoint && options.checkpoint_every > 0 &&
        row.iteration % options.checkpoint_every == 0) {
      update_so_far();
      options.on_checkpoint(result, strategy);
    }
  }
  result.iterations = strategy.iteration();
  result.final_x = strategy.current();
  result.final_loss = result.history.back().loss;
  result.seconds = elapsed();
  if (result.message.empty()) {
    result.message = std::string(ToString(result.termination)) + " after " + Str(result.iterations) +
                     " iterations and " + Str(result.evaluations) + " evaluations";
  }
  if (options.on_checkpoint) options.on_checkpoint(result, strategy);
  return result;
}

namespace {
std::vector<double> Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
// NaN travels as a number in CBOR and as null in JSON text; both read back as NaN.
double Num(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
Eigen::VectorXd Eig(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

nlohmann::json ToJsonWithoutHistory(const RunResult& r) {
  return {{"termination", ToString(r.termination)},
          {"message", r.message},
          {"best_x", Vec(r.best_x)},
          {"best_value", r.best_value},
          {"final_x", Vec(r.final_x)},
          {"final_loss", r.final_loss},
          {"evaluations", r.evaluations},
          {"iterations", r.iterations},
          {"seconds", r.seconds}};
}

nlohmann::json ToJson(const RunResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const IterationRecord& h : r.history) {
    rows.push_back(
        {h.iteration, h.evaluations, h.loss, h.alpha, h.subspace_fraction, h.cosine, h.variance, h.seconds});
  }
  nlohmann::json doc = ToJsonWithoutHistory(r);
  doc["history"] = std::move(rows);
  return doc;
}

namespace {

// Reads the history rows of ToJson.
std::vector<IterationRecord> HistoryFromJson(const nlohmann::json& rows) {
  std::vector<IterationRecord> history;
  for (const auto& row : rows) {
    if (!row.is_array() || row.size() != 8) throw std::invalid_argument("history rows must have 8 fields");
    IterationRecord h;
    h.iteration = JsonCounter(row[0]);
    h.evaluations = JsonCounter(row[1]);
    h.loss = Num(row[2]);
    h.alpha = Num(row[3]);
    h.subspace_fraction = Num(row[4]);
    h.cosine = Num(row[5]);
    h.variance = Num(row[6]);
    h.seconds = Num(row[7]);
    history.push_back(h);
  }
  return history;
}

}  // namespace

RunResult RunResultFromJson(const nlohmann::json& doc) {
  std::vector<IterationRecord> history;
  try {
    history = HistoryFromJson(doc.at("history"));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("run result: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("run result: ") + e.what());
  }
  return RunResultFromJson(doc, std::move(history));
}

RunResult RunResultFromJson(const nlohmann::json& doc, std::vector<IterationRecord> history) {
  try {
    RunResult r;
    r.message = doc.at("message").get<std::string>();
    r.best_x = Eig(doc.at("best_x"));
    // best_value is +inf until a finite value is seen, which JSON text writes as null (as it writes NaN).
    r.best_value = doc.at("best_value").is_null() ? std::numeric_limits<double>::infinity()
                                                  : doc.at("best_value").get<double>();
    r.final_x = Eig(doc.at("final_x"));
    r.final_loss = Num(doc.at("final_loss"));
    r.evaluations = JsonCounter(doc.at("evaluations"));
    r.iterations = JsonCounter(doc.at("iterations"));
    r.seconds = doc.at("seconds").get<double>();
    if (r.evaluations < 0)
      throw std::invalid_argument("evaluations = " + Str(r.evaluations) + " must be >= 0");
    if (r.iterations < 0) throw std::invalid_argument("iterations = " + Str(r.iterations) + " must be >= 0");
    if (!(r.seconds >= 0.0) || !std::isfinite(r.seconds)) {
      throw std::invalid_argument("seconds = " + Str(r.seconds) + " must be a finite number >= 0");
    }
    // best_x is empty until a finite value is seen, then a point like final_x.
    if (r.best_x.size() != 0 && r.best_x.size() != r.final_x.size()) {
      throw std::invalid_argument("best_x has " + Str(static_cast<std::int64_t>(r.best_x.size())) +
                                  " entries, final_x " + Str(static_cast<std::int64_t>(r.final_x.size())));
    }
    r.history = std::move(history);
    for (std::size_t i = 0; i < r.history.size(); ++i) {
      const IterationRecord& h = r.history[i];
      if (h.iteration < 0 || h.evaluations < 0) {
        throw std::invalid_argument("history row " + Str(static_cast<std::int64_t>(i)) +
                                    " has iteration = " + Str(h.iteration) +
                                    " and evaluations = " + Str(h.evaluations) + "; both must be >= 0");
      }
    }
    if (r.history.empty()) throw std::invalid_argument("history is empty");
    // Minimize writes one row per iteration from the start, and the counters of the last one; it spends no
    // evaluation that a row does not count except in a batch that ended the run (a non-finite value).
    for (std::size_t i = 1; i < r.history.size(); ++i) {
      const IterationRecord &before = r.history[i - 1], &row = r.history[i];
      if (row.iteration != before.iteration + 1 || row.evaluations < before.evaluations) {
        throw std::invalid_argument("history row " + Str(static_cast<std::int64_t>(i)) + " (iteration " +
                                    Str(row.iteration) + ", evaluations " + Str(row.evaluations) +
                                    ") does not follow row " + Str(static_cast<std::int64_t>(i - 1)) +
                                    " (iteration " + Str(before.iteration) + ", evaluations " +
                                    Str(before.evaluations) + ")");
      }
    }
    const IterationRecord& last = r.history.back();
    if (r.iterations != last.iteration) {
      throw std::invalid_argument("iterations = " + Str(r.iterations) +
                                  " differs from the last history row's " + Str(last.iteration));
    }
    if (r.evaluations < last.evaluations) {
      throw std::invalid_argument("evaluations = " + Str(r.evaluations) +
                                  " is below the last history row's " + Str(last.evaluations));
    }
    // The best is the smallest finite value seen, with its point; +inf and no point until there is one.
    const bool none_yet = r.best_value == std::numeric_limits<double>::infinity();
    if (!(none_yet || std::isfinite(r.best_value)) || none_yet != (r.best_x.size() == 0)) {
      throw std::invalid_argument("best_value = " + Str(r.best_value) + " with " +
                                  Str(static_cast<std::int64_t>(r.best_x.size())) +
                                  " entries of best_x: a run has a finite best with its point, or +inf "
                                  "(null) and none");
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("run result: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("run result: ") + e.what());
  }
}

namespace {
RunResult MinimizeWith(std::unique_ptr<GradientEs> strategy, const Objective& f, const RunOptions& run,
                       int threads) {
  std::unique_ptr<Evaluator> ev = MakeEvaluator(threads);
  return Minimize(*strategy, f, *ev, run);
}
void CheckSize(const Objective& f, const Eigen::VectorXd& x0) {
  if (x0.size() != f.dimension()) {
    throw std::invalid_argument("x0 has size " + Str(static_cast<int>(x0.size())) + " but the objective '" +
                                f.name() + "' has dimension " + Str(f.dimension()));
  }
}
}  // namespace

RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const SgesOptions& options,
                   const RunOptions& run, int threads) {
  CheckSize(f, x0);
  return MinimizeWith(MakeSges(x0, options), f, run, threads);
}

RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const VanillaEsOptions& options,
                   const RunOptions& run, int threads) {
  CheckSize(f, x0);
  return MinimizeWith(MakeVanillaEs(x0, options), f, run, threads);
}

RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const GuidedEsOptions& options,
                   const RunOptions& run, int threads) {
  CheckSize(f, x0);
  return MinimizeWith(MakeGuidedEs(x0, options), f, run, threads);
}

RunResult Minimize(const Objective& f, const Eigen::VectorXd& x0, const AseboOptions& options,
                   const RunOptions& run, int threads) {
  CheckSize(f, x0);
  return MinimizeWith(MakeAsebo(x0, options), f, run, threads);
}

}  // namespace sges
