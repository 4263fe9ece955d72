// The paper's black-box study in one call: a grid of functions x algorithms x seeds with the learning rate
// chosen per function, run on worker threads, summarised in CSV tables, figures and a report. `sges compare`
// is this with its flags parsed.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "sges/experiments/compare_plan.h"
#include "sges/experiments/compare_runner.h"

namespace sges::experiments {

/// How and where a comparison runs; nothing here changes its results.
struct CompareJob {
  std::filesystem::path out;    ///< The output directory (compare.json, the tables, runs/, figures/, report).
  bool resume = false;          ///< Continue the comparison in out: its finished runs are kept.
  bool force = false;           ///< Replace a previous comparison in out (without resume).
  int threads = 1;              ///< Runs at once, each single-threaded.
  StrategyMaker make_strategy;  ///< Builds every run's strategy.
  /// Called once, when the runs are about to start: returns the flag that stops them (null: never), so that
  /// a stop signal's handler is installed only then.
  std::function<const std::atomic<bool>*()> stop_flag;
  std::string command_line;  ///< The command as invoked, for the report (empty: the full command).
};

/// How a comparison ended.
enum class CompareEnd {
  kComplete,         ///< Every run, table, figure and the report are written.
  kAlreadyComplete,  ///< A resumed comparison that had already ended: nothing was done.
  kFiguresFailed,    ///< Everything is written, but gnuplot failed on a figure (the report says why).
  kInterrupted,      ///< The stop flag was set: the finished runs are saved, and a resume takes them up.
};

/// Runs the comparison of settings into job.out, printing its progress on stderr and its summary on stdout;
/// throws SettingsError for settings and SessionError for an output directory it refuses (before it writes
/// anything: the checks and lock of sges::OutputDirectory), and std::runtime_error on I/O errors.
CompareEnd RunComparison(const CompareSettings& settings, const CompareJob& job);

}  // namespace sges::experiments
