#include "strategy_flags.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sges::cli {

void CheckMaxCondition(double value) {
  CmaesOptions cma;
  cma.max_condition = value;
  if (std::string why; !cma.IsValid(&why)) throw std::invalid_argument("CmaesOptions: " + why);
}

void StrategyFlags::Add(CLI::App* app, bool with_algo) {
  if (with_algo) app->add_option("--algo", algo, "Algorithm: " + AlgorithmNames())->capture_default_str();
  app->add_option("--pop", pop, "P: antithetic direction pairs per iteration")->capture_default_str();
  app->add_option("--sigma", sigma, "Perturbation scale sigma (default 0.01/sqrt(n))");
  app->add_option("--lr", lr,
                  "Learning rate eta (default 0.5/n, the study's choice on Sphere; docs/blackbox.md has each "
                  "function's)");
  app->add_option("--step", step, "Step rule: sgd, momentum or adam")->capture_default_str();
  app->add_option("--momentum", momentum, "Momentum beta of --step momentum")->capture_default_str();
  app->add_option("--k", k, "Subspace dimension k (last k estimates)")->capture_default_str();
  app->add_option("--warmup", warmup, "Warm-up iterations Tw >= k of plain ES (default k)");
  app->add_option("--alpha0", alpha0, "Initial alpha")->capture_default_str();
  app->add_option("--delta", delta, "Alpha step factor delta > 1")->capture_default_str();
  app->add_option("--alpha-max", alpha_max, "Upper clamp kappa1 of alpha")->capture_default_str();
  app->add_option("--alpha-min", alpha_min, "Lower clamp kappa2 of alpha")->capture_default_str();
  app->add_flag("--fixed-alpha", fixed_alpha, "Keep alpha at --alpha0 (no adaptation)");
  app->add_option("--exploration", exploration, "Non-subspace draws: full or complement")
      ->capture_default_str();
  app->add_option("--normalization", normalization, "Direction scaling: gaussian or exact-norm")
      ->capture_default_str();
  app->add_flag("--inverse-cov", inverse_cov, "Use the Sigma^-1 estimator of the paper's Eq. 5");
  app->add_option("--elite", elite, "Keep the b best directions (0 keeps all)")->capture_default_str();
  app->add_flag("--std-normalize", std_normalize, "Divide the estimate by the std of the kept values");
  AddAlgorithmSettings(app);
}

void StrategyFlags::AddAlgorithmSettings(CLI::App* app) {
  app->add_option("--cmaes-pop", cmaes_pop, "CMA-ES population lambda >= 2 (0: 2 * --pop)")
      ->capture_default_str();
  app->add_option("--eigen-gap", eigen_gap, "CMA-ES generations between eigendecompositions (0: automatic)")
      ->capture_default_str();
  app->add_option("--cmaes-threads", cmaes_threads, "CMA-ES threads for its matrix products (same results)")
      ->capture_default_str();
  app->add_option("--cmaes-max-cond", cmaes_max_cond,
                  "CMA-ES: stop once C's condition number exceeds this (pycma's tolconditioncov; 0: never)")
      ->capture_default_str();
  app->add_option("--noise-table", noise_table, "Entries of the shared noise table")->capture_default_str();
  app->add_option("--ges-alpha", ges_alpha, "Guided ES: isotropic weight a in [0, 1]")->capture_default_str();
  app->add_option("--asebo-threshold", asebo_threshold, "ASEBO: variance share the kept components explain")
      ->capture_default_str();
  app->add_option("--asebo-min-components", asebo_min_components, "ASEBO: at least this many components")
      ->capture_default_str();
  app->add_option("--asebo-ratio", asebo_ratio,
                  "ASEBO: a from in-over-out (SGES paper) or out-over-in (ASEBO)")
      ->capture_default_str();
  app->add_option(
         "--asebo-complement", asebo_complement,
         "ASEBO: 'out' of the subspace is the full complement (full) or the other eigenvectors (history)")
      ->capture_default_str();
  app->add_option("--asebo-alpha0", asebo_alpha0, "ASEBO: a after the warm-up")->capture_default_str();
  app->add_option("--asebo-truncation", asebo_truncation,
                  "ASEBO: covariance truncation budget (share of trace)")
      ->capture_default_str();
}

StrategyConfig StrategyFlags::Resolve(int n, std::uint64_t seed) const {
  StrategyConfig c;
  c.algo = algo;
  c.seed = seed;
  c.num_directions = pop;
  c.sigma = sigma.value_or(0.01 / std::sqrt(static_cast<double>(n)));
  c.learning_rate = lr.value_or(0.5 / n);
  c.step = StepKindFromString(step);
  c.momentum = momentum;
  c.subspace_dim = k;
  c.warmup = warmup.value_or(k);
  c.alpha0 = alpha0;
  c.delta = delta;
  c.alpha_max = alpha_max;
  c.alpha_min = alpha_min;
  c.adaptive_alpha = !fixed_alpha;
  c.exploration = ExplorationFromString(exploration);
  c.normalization = NormalizationFromString(normalization);
  c.inverse_covariance = inverse_cov;
  c.num_elite = elite;
  c.normalize_by_std = std_normalize;
  ApplyAlgorithmSettings(&c);
  return c;
}

void StrategyFlags::ApplyAlgorithmSettings(StrategyConfig* c) const {
  CheckMaxCondition(cmaes_max_cond);
  c->cmaes_population = cmaes_pop;
  c->cmaes_eigen_gap = eigen_gap;
  c->cmaes_threads = cmaes_threads;
  c->cmaes_max_condition = cmaes_max_cond;
  c->noise_table_size = noise_table;
  c->ges_alpha = ges_alpha;
  c->asebo_threshold = asebo_threshold;
  c->asebo_min_components = asebo_min_components;
  c->asebo_ratio = AseboRatioFromString(asebo_ratio);
  c->asebo_complement = AseboComplementFromString(asebo_complement);
  c->asebo_alpha0 = asebo_alpha0;
  c->asebo_truncation = asebo_truncation;
}

nlohmann::json ToJson(const StrategyConfig& c) {
  nlohmann::json j = {{"algo", c.algo},
                      {"seed", c.seed},
                      {"pop", c.num_directions},
                      {"sigma", c.sigma},
                      {"lr", c.learning_rate},
                      {"step", ToString(c.step)},
                      {"momentum", c.momentum},
                      {"k", c.subspace_dim},
                      {"warmup", c.warmup},
                      {"alpha0", c.alpha0},
                      {"delta", c.delta},
                      {"alpha-max", c.alpha_max},
                      {"alpha-min", c.alpha_min},
                      {"fixed-alpha", !c.adaptive_alpha},
                      {"exploration", ToString(c.exploration)},
                      {"normalization", ToString(c.normalization)},
                      {"inverse-cov", c.inverse_covariance},
                      {"elite", c.num_elite},
                      {"std-normalize", c.normalize_by_std}};
  j.update(AlgorithmSettingsToJson(c));
  return j;
}

nlohmann::json AlgorithmSettingsToJson(const StrategyConfig& c) {
  return {{"cmaes-pop", c.cmaes_population},        {"eigen-gap", c.cmaes_eigen_gap},
          {"cmaes-threads", c.cmaes_threads},       {"cmaes-max-cond", c.cmaes_max_condition},
          {"noise-table", c.noise_table_size},      {"ges-alpha", c.ges_alpha},
          {"asebo-threshold", c.asebo_threshold},   {"asebo-min-components", c.asebo_min_components},
          {"asebo-ratio", ToString(c.asebo_ratio)}, {"asebo-complement", ToString(c.asebo_complement)},
          {"asebo-alpha0", c.asebo_alpha0},         {"asebo-truncation", c.asebo_truncation}};
}

}  // namespace sges::cli
