// Whether a resumed run goes on under the budget it is given now, is already complete, or is refused.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "sges/loop/run_result.h"

namespace sges {

/// What a resume does under the budget given now.
struct ResumeVerdict {
  bool complete = false;  ///< True: the run is complete under that budget, and is left as it is.
  std::string message;    ///< For a complete run, the sentence to print ("DIR is already complete (...)").
};

/// For a resumed Minimize run (`sges run`): previous is the checkpoint's result, ended its termination as
/// recorded, before and now the recorded and the given options (keys "budget" and "max-iterations"), out the
/// run's path. A budget only says where a run stops: an unfinished run (not run, or stopped by the user)
/// goes on, and is refused (SessionError naming the flag) under a budget it has already passed; a finished
/// one goes on only if the budget it ended on grew.
ResumeVerdict ResumeOfRun(const RunResult& previous, const std::string& ended, const nlohmann::json& before,
                          const nlohmann::json& now, const std::string& out);

/// The counters of a training, for ResumeOfTraining.
struct TrainingCounts {
  std::int64_t timesteps = 0;   ///< Timesteps done.
  std::int64_t iterations = 0;  ///< Iterations done.
  std::string stopped;          ///< Why the strategy stopped itself ("" if it did not).
};

/// For a resumed training that is done under the limits given now (max_timesteps, max_iterations; 0:
/// none): before are the recorded options (keys "timesteps" and "iterations"). A training that had reached
/// its own limit, or whose strategy stopped, is complete; one that had not is refused (SessionError naming
/// the flag), as ResumeOfRun refuses a budget already passed.
ResumeVerdict ResumeOfTraining(const TrainingCounts& done, const nlohmann::json& before,
                               std::int64_t max_timesteps, std::int64_t max_iterations,
                               const std::string& out);

}  // namespace sges
