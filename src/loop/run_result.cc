#include "sges/loop/run_result.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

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
    case Termination::kStagnation:
      return "stagnation";
    case Termination::kStepTolerance:
      return "step_tolerance";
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

}  // namespace sges
