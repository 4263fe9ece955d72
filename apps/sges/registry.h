// The command line's name -> strategy factories (the only place where names meet constructors).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes_options.h"
#include "sges/core/noise_table.h"
#include "sges/es/asebo_sampler.h"
#include "sges/es/direction_set.h"
#include "sges/es/self_guided_sampler.h"
#include "sges/es/step_rule.h"
#include "sges/strategy.h"

namespace sges::cli {

/// Every strategy option the command line can set, already resolved (no "derive from n" left).
struct StrategyConfig {
  std::string algo = "sges";                               ///< Registry name.
  std::uint64_t seed = 0;                                  ///< Run seed.
  int num_directions = 50;                                 ///< P.
  double sigma = 0.0;                                      ///< sigma (resolved).
  double learning_rate = 0.0;                              ///< eta (resolved).
  StepKind step = StepKind::kSgd;                          ///< Step rule.
  double momentum = 0.9;                                   ///< Momentum beta.
  int subspace_dim = 20;                                   ///< k.
  int warmup = 20;                                         ///< Tw.
  double alpha0 = 0.5;                                     ///< Initial alpha.
  double delta = 1.005;                                    ///< Alpha step.
  double alpha_max = 0.7;                                  ///< kappa1.
  double alpha_min = 0.3;                                  ///< kappa2.
  bool adaptive_alpha = true;                              ///< Eq. 3 on or off.
  EmptyGroup empty_group = EmptyGroup::kFavour;            ///< Alpha's update when a group is empty.
  Mixing mixing = Mixing::kChoose;                         ///< How an SGES direction uses the subspace.
  bool feedback_lag = false;                               ///< SGES draws from last iteration's state.
  Exploration exploration = Exploration::kFullSpace;       ///< Non-subspace draws.
  Normalization normalization = Normalization::kGaussian;  ///< Direction scaling.
  bool inverse_covariance = false;                         ///< Sigma^-1 estimator.
  int cmaes_population = 0;      ///< CMA-ES lambda (0: 2 * num_directions); sigma0 is sigma.
  double cmaes_eigen_gap = 0.0;  ///< CMA-ES generations between eigendecompositions (0 = automatic).
  int cmaes_threads = 1;         ///< CMA-ES threads for its n x n products (same results).
  double cmaes_max_condition = CmaesOptions{}.max_condition;  ///< CMA-ES's max_condition (0 = no stop).
  int num_elite = 0;                                          ///< b (0 = all).
  bool normalize_by_std = false;                              ///< Divide by the std of kept values.
  std::int64_t noise_table_size = NoiseTable::kDefaultSize;   ///< Noise table entries.
  double ges_alpha = 0.5;                                     ///< Guided ES: isotropic weight a.
  double asebo_threshold = 0.995;  ///< ASEBO: explained-variance share of the kept components.
  int asebo_min_components = 10;   ///< ASEBO: lower bound on the number of components r.
  AseboRatio asebo_ratio = AseboRatio::kInOverOut;                 ///< ASEBO: how a adapts.
  AseboComplement asebo_complement = AseboComplement::kFullSpace;  ///< ASEBO: "out" of the subspace.
  double asebo_alpha0 = 0.5;                                       ///< ASEBO: a after the warm-up.
  double asebo_truncation = 1e-3;                                  ///< ASEBO: covariance truncation budget.
};

/// Builds a strategy at x0 from a config.
using StrategyFactory = std::function<std::unique_ptr<Strategy>(const StrategyConfig&, Eigen::VectorXd,
                                                                std::shared_ptr<const NoiseTable>)>;

/// One registered algorithm.
struct AlgorithmEntry {
  std::string name;         ///< Name given to --algo.
  std::string description;  ///< One line for `sges list`.
  StrategyFactory make;     ///< Its factory.
};

/// Returns every registered algorithm.
const std::vector<AlgorithmEntry>& Algorithms();
/// Returns the names of the registered algorithms, comma-separated.
std::string AlgorithmNames();
/// Builds the strategy named by config.algo; throws std::invalid_argument for an unknown name.
std::unique_ptr<Strategy> MakeStrategy(const StrategyConfig& config, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable> table = nullptr);

}  // namespace sges::cli
