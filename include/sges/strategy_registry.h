// Strategies by name: the algorithms `sges run`, `sges train` and the Python package build, and the defaults
// they take for the dimension (the only place where names meet constructors).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sges/core/noise_table.h"
#include "sges/core/options_description.h"
#include "sges/strategy.h"

namespace sges {

/// What a strategy is built from: the algorithm, the seed, the dimension and option values by key.
///
/// A key the algorithm's options lack is ignored (ges-isotropic-weight with algo sges). A key not given takes
/// the paper's black-box default for n: sigma = 0.01 / sqrt(n), lr = 0.5 / n, warmup = k, CMA-ES's
/// lambda = 2 * pop and sigma0 = sigma; every other one its options struct's default.
struct StrategySettings {
  std::string algo = "sges";                  ///< Registry name.
  std::uint64_t seed = 0;                     ///< Run seed.
  int n = 1;                                  ///< Dimension.
  std::map<std::string, OptionValue> values;  ///< Option values by key.
};

/// Builds a strategy at x0 from settings, and writes the options it was built with into *recorded (by key).
using StrategyFactory = std::function<std::unique_ptr<Strategy>(
    const StrategySettings&, Eigen::VectorXd, std::shared_ptr<const NoiseTable>, nlohmann::json* recorded)>;

/// The family of an algorithm: what it is built on, and so what it needs besides its options.
enum class AlgorithmFamily {
  kGradientEs,  ///< A GradientEs: draws its directions from a shared NoiseTable.
  kCmaes,       ///< CMA-ES or sep-CMA-ES (restarting or not): draws its own samples.
};

/// One registered algorithm.
struct AlgorithmEntry {
  std::string name;                                       ///< Name given to --algo.
  std::string description;                                ///< One line for `sges list`.
  std::vector<OptionField> fields;                        ///< Its options' fields, from their description.
  StrategyFactory make;                                   ///< Its factory.
  AlgorithmFamily family = AlgorithmFamily::kGradientEs;  ///< What it is built on.
};

/// Returns every registered algorithm.
const std::vector<AlgorithmEntry>& Algorithms();
/// Returns the names of the registered algorithms, comma-separated.
std::string AlgorithmNames();
/// Returns the entry of the algorithm named name; throws OptionError (field algo) for an unknown name.
const AlgorithmEntry& FindAlgorithm(const std::string& name);
/// Builds the strategy settings.algo names; throws OptionError for an unknown name or a refused value.
/// recorded, when not null, receives {"algo": ..., key: value, ...} for every option of the algorithm.
std::unique_ptr<Strategy> MakeStrategy(const StrategySettings& settings, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable> table = nullptr,
                                       nlohmann::json* recorded = nullptr);
/// Returns the noise table size settings give (noise-table), checked; NoiseTable::SizeFor(n) for 0 or none.
std::int64_t NoiseTableSize(const StrategySettings& settings);
/// Returns the noise table the algorithm of settings draws from, NoiseTableSize(settings) entries filled on
/// threads threads, or null for an algorithm that draws none (AlgorithmFamily::kCmaes); throws OptionError
/// as MakeStrategy does.
std::shared_ptr<const NoiseTable> MakeNoiseTable(const StrategySettings& settings, int threads = 1);

}  // namespace sges
