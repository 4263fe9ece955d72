// The black-box comparison: running one planned run, and a list of them on worker threads, each saved as it
// ends so that an interrupted comparison resumes.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sges/core/noise_table.h"
#include "sges/driver.h"
#include "sges/eval/thread_pool.h"
#include "sges/experiments/compare_plan.h"
#include "sges/strategy.h"

namespace sges::experiments {

class ProgressMeter;

/// What one run produced.
struct RunOutcome {
  Termination termination = Termination::kNotRun;               ///< Why it ended.
  std::string message;                                          ///< The driver's sentence about the end.
  double final_loss = std::numeric_limits<double>::infinity();  ///< f at the last iterate; inf if diverged.
  double seconds = 0.0;                                         ///< Wall-clock seconds of the run.
  double cpu_seconds = 0.0;                                     ///< CPU seconds of the thread that ran it.
  std::int64_t iterations = 0;                                  ///< Iterations completed.
  std::int64_t evaluations = 0;                                 ///< Evaluations spent (probes excluded).
  std::vector<IterationRecord> history;                         ///< One row per iteration, row 0 the start.

  /// Returns true if the run met a NaN or infinite value (its loss counts as +inf).
  bool diverged() const;
};

/// Builds the strategy of spec.algo for one run of a comparison at x0, with table the noise table of
/// spec.seed (null for the algorithms without a learning rate); throws std::invalid_argument on settings it
/// refuses. The command line's is its algorithm registry, so that --algos takes the names of `sges list`.
using StrategyMaker =
    std::function<std::unique_ptr<Strategy>(const CompareSettings& settings, const RunSpec& spec,
                                            Eigen::VectorXd x0, std::shared_ptr<const NoiseTable> table)>;

/// Runs spec single-threaded with the strategy make builds; table is the noise table of spec.seed (or null
/// for CMA-ES); the run ends early (Termination::kUserStopped) once *stop is set, if stop is not null.
RunOutcome RunOne(const CompareSettings& settings, const RunSpec& spec, const StrategyMaker& make,
                  std::shared_ptr<const NoiseTable> table, const std::atomic<bool>* stop = nullptr);

/// Returns the path, relative to the output directory, of the record that marks spec's run as finished.
std::string OutcomePath(const RunSpec& spec);

/// Writes a finished run: its history to out_dir/spec.CsvPath(), then its record to
/// out_dir/OutcomePath(spec).
void SaveOutcome(const std::string& out_dir, const RunSpec& spec, const RunOutcome& outcome);

/// Reads a run saved by SaveOutcome; returns nothing if it is missing, unreadable or of another spec, or if
/// its history disagrees with its record (rows lost or changed: the run is then done again).
std::optional<RunOutcome> LoadOutcome(const std::string& out_dir, const RunSpec& spec);

/// What RunAll did besides running.
struct RunAllOptions {
  const std::atomic<bool>* stop = nullptr;  ///< Once set, no run starts and running ones end early.
  bool reuse_saved = false;  ///< Take the outcome of a run already saved instead of running it.
};

/// Runs every spec (its strategy built by make) over the workers of pool, saving each finished one
/// (SaveOutcome) as it ends; first_id is the progress id of specs[0]. Outcomes are in the order of specs
/// whatever the worker count. A run stopped early is not saved and its outcome has Termination::kUserStopped
/// (or kNotRun if it never started); *reused, if not null, counts the saved outcomes taken.
std::vector<RunOutcome> RunAll(const CompareSettings& settings, const std::vector<RunSpec>& specs,
                               const StrategyMaker& make,
                               const std::map<std::uint64_t, std::shared_ptr<const NoiseTable>>& tables,
                               const std::string& out_dir, int first_id, ThreadPool* pool,
                               ProgressMeter* progress, const RunAllOptions& options = {},
                               int* reused = nullptr);

}  // namespace sges::experiments
