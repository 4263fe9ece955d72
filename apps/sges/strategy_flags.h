// The strategy flags shared by `sges run` and `sges compare`, and how defaults derive from n.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "registry.h"
#include "sges/cmaes/cmaes_options.h"

namespace sges::cli {

/// Strategy flags as given; unset optionals take the paper's defaults for the dimension.
struct StrategyFlags {
  std::string algo = "sges";
  int pop = 50;
  std::optional<double> sigma;  // default 0.01 / sqrt(n)
  std::optional<double> lr;     // default 0.5 / n
  std::string step = "sgd";
  double momentum = 0.9;
  int k = 20;
  std::optional<int> warmup;  // default k
  double alpha0 = 0.5;
  double delta = 1.005;
  double alpha_max = 0.7;
  double alpha_min = 0.3;
  bool fixed_alpha = false;
  std::string exploration = "full";
  std::string normalization = "gaussian";
  bool inverse_cov = false;
  int cmaes_pop = 0;       // 0: 2 * pop
  double eigen_gap = 0.0;  // 0: automatic
  int cmaes_threads = 1;
  double cmaes_max_cond = CmaesOptions{}.max_condition;  // 0: no stop
  int elite = 0;
  bool std_normalize = false;
  std::int64_t noise_table = NoiseTable::kDefaultSize;
  double ges_alpha = 0.5;
  double asebo_threshold = 0.995;
  int asebo_min_components = 10;
  std::string asebo_ratio = "in-over-out";
  std::string asebo_complement = "full";
  double asebo_alpha0 = 0.5;
  double asebo_truncation = 1e-3;

  /// Registers the flags on app (with_algo: also --algo).
  void Add(CLI::App* app, bool with_algo = true);
  /// Registers only the flags of one algorithm's own settings (Guided ES, ASEBO, CMA-ES, the noise table):
  /// those sges train shares with sges run.
  void AddAlgorithmSettings(CLI::App* app);
  /// Copies the settings AddAlgorithmSettings registers into config.
  void ApplyAlgorithmSettings(StrategyConfig* config) const;
  /// Resolves the flags for dimension n and seed; throws std::invalid_argument naming a bad value.
  StrategyConfig Resolve(int n, std::uint64_t seed) const;
};

/// Throws std::invalid_argument with CmaesOptions's message unless value is a valid max_condition: checked
/// whatever the algorithm, so that a config.json (which records it for every one, and has no infinity) can
/// be read back.
void CheckMaxCondition(double value);

/// Returns the resolved config as JSON with the flag names as keys.
nlohmann::json ToJson(const StrategyConfig& config);
/// Returns the part of ToJson(config) that StrategyFlags::AddAlgorithmSettings's flags set.
nlohmann::json AlgorithmSettingsToJson(const StrategyConfig& config);

}  // namespace sges::cli
