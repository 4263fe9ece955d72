#include "sges/session/resume_budget.h"

#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/session/session_error.h"

namespace sges {
namespace {

// Whether a run that ended on its budget would go on under the new one: more evaluations for a run that
// used up its evaluations, an iteration limit raised or lifted for one that reached it.
bool BudgetGrew(const std::string& ended, const nlohmann::json& before, const nlohmann::json& now) {
  if (ended == ToString(Termination::kBudgetExhausted))
    return now.at("budget").get<double>() > before.at("budget").get<double>();
  if (ended != ToString(Termination::kMaxIterations)) return false;
  const std::int64_t old_limit = JsonInteger<std::int64_t>(before.at("max-iterations"));
  const std::int64_t new_limit = JsonInteger<std::int64_t>(now.at("max-iterations"));
  return new_limit == 0 || new_limit > old_limit;
}

}  // namespace

ResumeVerdict ResumeOfRun(const RunResult& previous, const std::string& ended, const nlohmann::json& before,
                          const nlohmann::json& now, const std::string& out) {
  const bool unfinished =
      ended == ToString(Termination::kNotRun) || ended == ToString(Termination::kUserStopped);
  const double budget = now.at("budget").get<double>();
  const std::int64_t max_iterations = JsonInteger<std::int64_t>(now.at("max-iterations"));
  // A budget under what the run has already spent cannot be met: an unfinished run is refused, a finished
  // one is left as it is.
  const std::int64_t spent = previous.evaluations, done = previous.iterations;
  const bool over_budget = static_cast<double>(spent) > budget;
  const bool passed = over_budget || (max_iterations > 0 && done > max_iterations);
  if (passed && unfinished) {
    throw SessionError(over_budget ? "--budget: " + Str(budget) + " is below the " + Str(spent) +
                                         " evaluations the run in " + out + " has already spent"
                                   : "--max-iterations: " + Str(max_iterations) + " is below the " +
                                         Str(done) + " iterations the run in " + out + " has already done");
  }
  if (unfinished || (!passed && BudgetGrew(ended, before, now))) return {};
  const std::string hint = ended == ToString(Termination::kBudgetExhausted)
                               ? "; to run on, resume with a larger --budget"
                           : ended == ToString(Termination::kMaxIterations)
                               ? "; to run on, resume with a larger --max-iterations (0: none)"
                           : ended == ToString(Termination::kStrategyStopped) ? "; " + previous.message
                                                                              : "";
  return {true, out + " is already complete (" + ended + ")" + hint};
}

ResumeVerdict ResumeOfTraining(const TrainingCounts& done, const nlohmann::json& before,
                               std::int64_t max_timesteps, std::int64_t max_iterations,
                               const std::string& out) {
  const std::int64_t old_timesteps = JsonInteger<std::int64_t>(before.at("timesteps"));
  const std::int64_t old_iterations = JsonInteger<std::int64_t>(before.at("iterations"));
  // A strategy that stopped itself (CMA-ES's condition number) finished its run whatever the budget.
  const bool finished = !done.stopped.empty() || (old_timesteps > 0 && done.timesteps >= old_timesteps) ||
                        (old_iterations > 0 && done.iterations >= old_iterations);
  if (!finished) {
    const bool by_timesteps = max_timesteps > 0 && done.timesteps >= max_timesteps;
    const std::string passed = by_timesteps ? "--timesteps: " + Str(max_timesteps) + " is not above the " +
                                                  Str(done.timesteps) + " timesteps"
                                            : "--iterations: " + Str(max_iterations) + " is not above the " +
                                                  Str(done.iterations) + " iterations";
    throw SessionError(passed + " that the unfinished run in " + out +
                       " has already done; nothing was done (resume without it to finish the run under its "
                       "own budget, or with a larger one)");
  }
  const std::string counts = out + " is already complete (" + Str(done.timesteps) + " timesteps, " +
                             Str(done.iterations) + " iterations)";
  if (!done.stopped.empty()) return {true, counts + ": " + done.stopped};
  return {true, counts + "; to train on, resume with a larger --timesteps or --iterations"};
}

}  // namespace sges
