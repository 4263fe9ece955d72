#include "registry.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/format.h"
#include "sges/es/factories.h"

namespace sges::cli {
namespace {

GradientEsOptions EsOptions(const StrategyConfig& c) {
  GradientEsOptions o;
  o.seed = c.seed;
  o.num_directions = c.num_directions;
  o.sigma = c.sigma;
  o.num_elite = c.num_elite;
  o.normalize_by_std = c.normalize_by_std;
  o.inverse_covariance = c.inverse_covariance;
  o.normalization = c.normalization;
  o.noise_table_size = c.noise_table_size;
  return o;
}

StepOptions Step(const StrategyConfig& c) {
  StepOptions o;
  o.kind = c.step;
  o.learning_rate = c.learning_rate;
  o.momentum = c.momentum;
  return o;
}

CmaesOptions CmaOptions(const StrategyConfig& c) {
  CmaesOptions o;
  o.seed = c.seed;
  // The CLI's bounds, checked here so that the message names its flags: CmaesOptions::IsValid would refuse a
  // lambda of 1, or a 2 * --pop below 2, with the library's hint "(or 0 for 4 + floor(3 ln n))", which is not
  // what --cmaes-pop 0 means here; a --pop of 0 gave lambda = 0, that is 4 + floor(3 ln n), without a word,
  // and a --pop of 2^30 or more overflowed. A negative --cmaes-pop had silently meant 2 * --pop.
  if (c.cmaes_population < 0 || c.cmaes_population == 1) {
    throw std::invalid_argument("--cmaes-pop: " + Str(c.cmaes_population) + " must be 0 (2 * --pop) or >= 2");
  }
  constexpr int kMaxPop = std::numeric_limits<int>::max() / 2;
  if (c.cmaes_population == 0 && (c.num_directions < 1 || c.num_directions > kMaxPop)) {
    throw std::invalid_argument("--pop: " + Str(c.num_directions) + " must be from 1 to " + Str(kMaxPop) +
                                " for CMA-ES (its lambda is 2 * --pop)");
  }
  // The library reads a sigma0 of 0 as 0.01 / sqrt(n); here --sigma already defaults to that, so an explicit
  // 0 (or a negative or non-finite value, which the library's message would answer with its "0 for" hint) is
  // refused as the ES algorithms refuse it.
  if (!(c.sigma > 0.0) || !std::isfinite(c.sigma)) {
    throw std::invalid_argument("--sigma: " + Str(c.sigma) + " must be a finite number > 0");
  }
  o.population = c.cmaes_population > 0 ? c.cmaes_population : 2 * c.num_directions;
  o.sigma0 = c.sigma;
  o.eigen_gap = c.cmaes_eigen_gap;
  o.threads = c.cmaes_threads;
  o.max_condition = c.cmaes_max_condition;
  return o;
}

std::unique_ptr<Strategy> MakeCmaes(const StrategyConfig& c, Eigen::VectorXd x0,
                                    std::shared_ptr<const NoiseTable>) {
  return std::make_unique<Cmaes>(std::move(x0), CmaOptions(c));
}

std::unique_ptr<Strategy> MakeSepCmaes(const StrategyConfig& c, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable>) {
  return std::make_unique<SepCmaes>(std::move(x0), CmaOptions(c));
}

std::unique_ptr<Strategy> MakeEs(const StrategyConfig& c, Eigen::VectorXd x0,
                                 std::shared_ptr<const NoiseTable> t) {
  return MakeVanillaEs(std::move(x0), VanillaEsOptions{EsOptions(c), Step(c)}, std::move(t));
}

std::unique_ptr<Strategy> MakeSgesFrom(const StrategyConfig& c, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable> t) {
  SgesOptions o;
  o.es = EsOptions(c);
  o.step = Step(c);
  o.sampler.subspace_dim = c.subspace_dim;
  o.sampler.warmup = c.warmup;
  o.sampler.exploration = c.exploration;
  o.sampler.alpha.alpha0 = c.alpha0;
  o.sampler.alpha.delta = c.delta;
  o.sampler.alpha.alpha_max = c.alpha_max;
  o.sampler.alpha.alpha_min = c.alpha_min;
  o.sampler.alpha.adaptive = c.adaptive_alpha;
  o.sampler.alpha.empty_group = c.empty_group;
  o.sampler.mixing = c.mixing;
  o.sampler.feedback_lag = c.feedback_lag;
  return MakeSges(std::move(x0), o, std::move(t));
}

std::unique_ptr<Strategy> MakeGuidedEsFrom(const StrategyConfig& c, Eigen::VectorXd x0,
                                           std::shared_ptr<const NoiseTable> t) {
  GuidedEsOptions o;
  o.es = EsOptions(c);
  o.step = Step(c);
  o.sampler.subspace_dim = c.subspace_dim;
  o.sampler.warmup = c.warmup;
  o.sampler.alpha = c.ges_alpha;
  return MakeGuidedEs(std::move(x0), o, std::move(t));
}

std::unique_ptr<Strategy> MakeAseboFrom(const StrategyConfig& c, Eigen::VectorXd x0,
                                        std::shared_ptr<const NoiseTable> t) {
  AseboOptions o;
  o.es = EsOptions(c);
  o.step = Step(c);
  o.sampler.subspace_dim = c.subspace_dim;
  o.sampler.warmup = c.warmup;
  o.sampler.threshold = c.asebo_threshold;
  o.sampler.min_components = c.asebo_min_components;
  o.sampler.ratio = c.asebo_ratio;
  o.sampler.complement = c.asebo_complement;
  o.sampler.alpha0 = c.asebo_alpha0;
  o.sampler.truncation = c.asebo_truncation;
  return MakeAsebo(std::move(x0), o, std::move(t));
}

}  // namespace

const std::vector<AlgorithmEntry>& Algorithms() {
  static const std::vector<AlgorithmEntry> entries = {
      {"es", "Vanilla ES: antithetic directions from N(0, I_n)", MakeEs},
      {"sges", "Self-Guided ES: hybrid subspace/full-space sampling with adaptive alpha", MakeSgesFrom},
      {"ges", "Guided ES: Gaussian directions around the span of the last k estimates (or surrogates)",
       MakeGuidedEsFrom},
      {"asebo", "ASEBO: directions around the principal subspace of a decayed gradient covariance",
       MakeAseboFrom},
      {"cmaes", "CMA-ES: full covariance, lambda = 2P, sigma0 = sigma, lazy eigendecomposition", MakeCmaes},
      {"sep-cmaes", "sep-CMA-ES: diagonal covariance, O(n lambda) per iteration", MakeSepCmaes},
  };
  return entries;
}

std::string AlgorithmNames() {
  std::string names;
  for (const auto& e : Algorithms()) names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

std::unique_ptr<Strategy> MakeStrategy(const StrategyConfig& config, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable> table) {
  for (const auto& e : Algorithms()) {
    if (e.name == config.algo) return e.make(config, std::move(x0), std::move(table));
  }
  throw std::invalid_argument("algo: unknown value '" + config.algo + "' (expected one of " +
                              AlgorithmNames() + ")");
}

}  // namespace sges::cli
