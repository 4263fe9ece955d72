// `sges compare`: the collected runs, the learning-rate choice and the per-(function, algorithm) summary.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sges/experiments/compare_plan.h"
#include "sges/experiments/compare_runner.h"

namespace sges::experiments {

/// A run with what it produced.
struct RunRecord {
  RunSpec spec;        ///< What ran.
  RunOutcome outcome;  ///< What it produced.
};

/// One candidate learning rate tried for a (function, algorithm).
struct LrCandidate {
  double lr_ref = 0.0;      ///< eta_ref.
  double final_loss = 0.0;  ///< Final loss on the selection seed (+inf if the run diverged).
  Termination termination = Termination::kNotRun;  ///< How the trial ended.
};

/// The learning rate chosen for a (function, algorithm): the candidate with the lowest final loss.
struct LrChoice {
  std::string func;                     ///< Function.
  std::string algo;                     ///< Algorithm.
  std::uint64_t seed = 0;               ///< The seed the candidates ran on.
  double chosen = 0.0;                  ///< Chosen eta_ref.
  bool all_diverged = false;            ///< Every candidate diverged (the smallest one is taken).
  std::vector<LrCandidate> candidates;  ///< In the order of --lrs.
};

/// Returns one choice per (function, algorithm with a learning rate) from the lr-trial runs among runs.
/// Ties go to the earlier candidate in --lrs; if all diverge, the smallest eta_ref is chosen.
std::vector<LrChoice> ChooseLearningRates(const CompareSettings& settings,
                                          const std::vector<RunRecord>& runs);

/// Everything a comparison produced.
struct Comparison {
  CompareSettings settings;          ///< What was compared.
  std::vector<LrChoice> lr_choices;  ///< The learning-rate choices.
  std::vector<RunRecord> runs;       ///< Every run (lr trials, grid, variance and k runs).

  /// Returns the choice for (func, algo), or null (algorithms without a learning rate).
  const LrChoice* Choice(const std::string& func, const std::string& algo) const;
  /// Returns the runs of a kind for (func, algo) with subspace dimension k (any k if k is 0), in seed order.
  std::vector<const RunRecord*> Select(RunKind kind, const std::string& func, const std::string& algo,
                                       int k = 0) const;
};

/// The statistics of one (function, algorithm) over the seeds of the grid.
struct SummaryRow {
  std::string func;                 ///< Function.
  std::string algo;                 ///< Algorithm.
  std::optional<double> lr_ref;     ///< Chosen eta_ref (none for CMA-ES).
  std::optional<double> lr;         ///< eta = eta_ref / n.
  int runs = 0;                     ///< Seeds.
  int diverged = 0;                 ///< Runs that met NaN or infinity (their loss counts as +inf).
  int stopped = 0;                  ///< Runs the strategy ended early (CMA-ES past its max_condition).
  double median_loss = 0.0;         ///< Median final loss.
  double min_loss = 0.0;            ///< Smallest final loss.
  double max_loss = 0.0;            ///< Largest final loss.
  double median_seconds = 0.0;      ///< Median wall seconds per run.
  double mean_seconds = 0.0;        ///< Mean wall seconds per run.
  double median_cpu_seconds = 0.0;  ///< Median CPU seconds per run (the run's thread only).
  double mean_cpu_seconds = 0.0;    ///< Mean CPU seconds per run.
};

/// Returns one row per (function, algorithm) in the order of --funcs and --algos.
std::vector<SummaryRow> Summarize(const Comparison& comparison);

/// Returns the median of values (the mean of the middle two for an even count; NaN if empty).
double Median(std::vector<double> values);

}  // namespace sges::experiments
