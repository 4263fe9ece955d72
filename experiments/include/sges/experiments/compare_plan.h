// The black-box comparison (`sges compare`): its settings and the list of runs it consists of.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes_options.h"
#include "sges/core/noise_table.h"

namespace sges::experiments {

/// Settings or an output directory that a comparison refuses; the message starts with the `sges compare`
/// flag that gave the value ("--seeds: empty range '3..1'"), and the command line exits with status 2.
class SettingsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Everything that decides a comparison's results (the worker count does not).
struct CompareSettings {
  std::vector<std::string> funcs;    ///< Benchmark functions.
  std::vector<std::string> algos;    ///< Registered algorithm names.
  std::vector<std::uint64_t> seeds;  ///< Run seeds; the first one selects the learning rates.
  std::vector<double> lr_refs;       ///< Candidate learning rates eta_ref (eta = eta_ref / n).
  std::int64_t budget = 100'000;     ///< Evaluations per run.
  int dim = 1000;                    ///< n.
  int pop = 50;                      ///< P: direction pairs per iteration (CMA-ES: lambda = 2P).
  int k = 20;                        ///< Subspace dimension k (warm-up Tw = k).
  std::optional<double> sigma;       ///< sigma (default 0.01 / sqrt(n)).
  std::vector<int> ks;               ///< Fig. 2c: the k of the extra SGES runs on Sphere.
  int variance_repeats = 10;         ///< Fig. 2b: estimates per variance probe.
  int variance_every = 20;           ///< Fig. 2b: iterations between probes.
  std::int64_t noise_table = NoiseTable::kLargeSize;        ///< Noise table entries.
  double cmaes_max_condition = CmaesOptions{}.max_condition;  ///< CMA-ES's max_condition (0: no stop).
};

/// Returns true for the algorithms that take a learning rate (everything but the CMA-ES family).
bool HasLearningRate(const std::string& algo);

/// Returns the name an algorithm has in the paper ("Vanilla ES", "SGES", ...; otherwise the name itself).
std::string AlgoTitle(const std::string& algo);
/// Returns the colour an algorithm's curves have in the figures (an orange for one without its own).
std::string AlgoColor(const std::string& algo);
/// Returns a function's name capitalised ("Sphere").
std::string FuncTitle(const std::string& func);

/// Why a run is part of the comparison.
enum class RunKind {
  kLrTrial,   ///< A candidate learning rate on the first seed.
  kGrid,      ///< The main grid: function x algorithm x seed at the chosen learning rate.
  kVariance,  ///< Sphere with the estimator-variance probe on (Fig. 2b).
  kSubspace,  ///< SGES on Sphere with another k (Fig. 2c).
};

/// Returns "lr-trial", "grid", "variance" or "k"; "invalid RunKind (n)" for n outside them.
std::string ToString(RunKind kind);

/// One run of one strategy on one function.
struct RunSpec {
  RunKind kind = RunKind::kGrid;  ///< Why it runs.
  std::string func;               ///< Function name.
  std::string algo;               ///< Algorithm name.
  std::uint64_t seed = 0;         ///< Run seed.
  double lr_ref = 0.0;            ///< eta_ref (0 for algorithms without a learning rate).
  int k = 20;                     ///< Subspace dimension.
  bool variance_probe = false;    ///< Whether the variance probe is on.

  /// Returns the history CSV's path relative to the output directory.
  std::string CsvPath() const;
  /// Returns a short human-readable label ("sphere sges seed 2016 lr 0.5").
  std::string Label() const;
};

/// Returns the runs that need no chosen learning rate: the CMA-ES grid runs and every learning-rate trial.
std::vector<RunSpec> FirstPhaseRuns(const CompareSettings& settings);

/// Returns the runs after the learning rates are chosen: grid runs on the other seeds, the variance and the
/// k runs; lr_ref_of(func, algo) gives the chosen eta_ref.
std::vector<RunSpec> SecondPhaseRuns(
    const CompareSettings& settings,
    const std::function<double(const std::string&, const std::string&)>& lr_ref_of);

/// Parses "a,b,c" into its items; throws SettingsError naming flag on an empty item or a duplicate.
std::vector<std::string> ParseNameList(const std::string& flag, const std::string& text);
/// Returns items as ParseNameList reads them: "a,b,c".
std::string JoinNames(const std::vector<std::string>& items);
/// Parses seeds such as "2016..2020", "1,5,9" or "1..3,7"; throws SettingsError naming flag.
std::vector<std::uint64_t> ParseSeedList(const std::string& flag, const std::string& text);
/// Parses positive numbers such as "0.5,0.1"; throws SettingsError naming flag.
std::vector<double> ParsePositiveList(const std::string& flag, const std::string& text);
/// Parses positive integers such as "2,5,10"; throws SettingsError naming flag.
std::vector<int> ParsePositiveIntList(const std::string& flag, const std::string& text);

}  // namespace sges::experiments
