#include "sges/strategy_registry.h"

#include <cmath>
#include <limits>
#include <string>

#include "sges/cmaes/restarting_cmaes.h"
#include "sges/es/factories.h"

namespace sges {
namespace {

// Sets every value of settings whose key the description has.
template <class O>
void Apply(const OptionsDescription<O>& d, const StrategySettings& s, O* o) {
  for (const auto& [key, value] : s.values) {
    if (d.Find(key) != nullptr) d.Set(o, key, value);
  }
}

bool Given(const StrategySettings& s, const char* key) { return s.values.count(key) > 0; }

// The ES family: the paper's sigma and eta for n, then the values given; Tw is k unless given.
template <class O>
O EsOptions(const StrategySettings& s) {
  O o;
  o.es.seed = s.seed;
  o.es.sigma = 0.01 / std::sqrt(static_cast<double>(s.n));
  o.step.learning_rate = 0.5 / s.n;
  Apply(O::Description(), s, &o);
  o.es.seed = s.seed;
  if constexpr (requires { o.sampler.warmup; }) {
    if (!Given(s, "warmup")) o.sampler.warmup = o.sampler.subspace_dim;
  }
  return o;
}

// CMA-ES: lambda = 2 * pop (P antithetic pairs are 2P evaluations) unless --lambda gives it (its 0 means
// 2 * pop here too, as config files have always recorded it), and sigma0 = the ES family's sigma.
CmaesOptions CmaOptions(const StrategySettings& s) {
  CmaesOptions o;
  const auto& d = CmaesOptions::Description();
  o.sigma0 = 0.01 / std::sqrt(static_cast<double>(s.n));
  const auto pop = s.values.find("pop");
  const OptionValue pairs =
      pop == s.values.end() ? GradientEsOptions::Description().Find("pop")->default_value : pop->second;
  const std::int64_t p = std::get<std::int64_t>(GradientEsOptions::Description().Find("pop")->Checked(pairs));
  if (p > std::numeric_limits<int>::max() / 2) {
    throw OptionError("CmaesOptions",
                      Refusal{"population", "pop", std::to_string(p),
                              "must be <= " + std::to_string(std::numeric_limits<int>::max() / 2) +
                                  " (lambda is 2 * pop)"});
  }
  Apply(d, s, &o);
  if (o.population == 0) o.population = static_cast<int>(2 * p);
  o.seed = s.seed;
  return o;
}

template <class O>
StrategyFactory EsFactory(std::unique_ptr<GradientEs> (*make)(Eigen::VectorXd, const O&,
                                                              std::shared_ptr<const NoiseTable>)) {
  return [make](const StrategySettings& s, Eigen::VectorXd x0, std::shared_ptr<const NoiseTable> table,
                nlohmann::json* recorded) -> std::unique_ptr<Strategy> {
    const O o = EsOptions<O>(s);
    if (recorded != nullptr) *recorded = O::Description().ToJson(o);
    return make(std::move(x0), o, std::move(table));
  };
}

// make is MakeCmaes or MakeSepCmaes (which restart if --restarts says so).
StrategyFactory CmaFactory(std::unique_ptr<Strategy> (*make)(Eigen::VectorXd, const CmaesOptions&)) {
  return [make](const StrategySettings& s, Eigen::VectorXd x0, std::shared_ptr<const NoiseTable>,
                nlohmann::json* recorded) -> std::unique_ptr<Strategy> {
    const CmaesOptions o = CmaOptions(s);
    if (recorded != nullptr) *recorded = CmaesOptions::Description().ToJson(o);
    return make(std::move(x0), o);
  };
}

// CMA-ES's fields as the command line reads them: a --lambda of 0 is 2 * --pop.
std::vector<OptionField> CmaFields() {
  std::vector<OptionField> fields = CmaesOptions::Description().fields();
  for (OptionField& f : fields) {
    if (f.key == "lambda") f.range.special_meaning = "2 * --pop";
  }
  return fields;
}

}  // namespace

const std::vector<AlgorithmEntry>& Algorithms() {
  static const std::vector<AlgorithmEntry> entries = {
      {"es", "Vanilla ES: antithetic directions from N(0, I_n)", VanillaEsOptions::Description().fields(),
       EsFactory<VanillaEsOptions>(MakeVanillaEs)},
      {"sges", "Self-Guided ES: hybrid subspace/full-space sampling with adaptive alpha",
       SgesOptions::Description().fields(), EsFactory<SgesOptions>(MakeSges)},
      {"ges", "Guided ES: Gaussian directions around the span of the last k estimates (or surrogates)",
       GuidedEsOptions::Description().fields(), EsFactory<GuidedEsOptions>(MakeGuidedEs)},
      {"asebo", "ASEBO: directions around the principal subspace of a decayed gradient covariance",
       AseboOptions::Description().fields(), EsFactory<AseboOptions>(MakeAsebo)},
      {"cmaes", "CMA-ES: full covariance, lambda = 2P, sigma0 = sigma, lazy eigendecomposition", CmaFields(),
       CmaFactory(MakeCmaes), AlgorithmFamily::kCmaes},
      {"sep-cmaes", "sep-CMA-ES: diagonal covariance, O(n lambda) per iteration", CmaFields(),
       CmaFactory(MakeSepCmaes), AlgorithmFamily::kCmaes},
  };
  return entries;
}

std::string AlgorithmNames() {
  std::string names;
  for (const auto& e : Algorithms()) names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

const AlgorithmEntry& FindAlgorithm(const std::string& name) {
  for (const auto& e : Algorithms()) {
    if (e.name == name) return e;
  }
  throw OptionError("algorithm", Refusal{"algo", "algo", name, "is not one of " + AlgorithmNames()});
}

std::unique_ptr<Strategy> MakeStrategy(const StrategySettings& settings, Eigen::VectorXd x0,
                                       std::shared_ptr<const NoiseTable> table, nlohmann::json* recorded) {
  const AlgorithmEntry& e = FindAlgorithm(settings.algo);
  nlohmann::json options;
  auto strategy = e.make(settings, std::move(x0), std::move(table), &options);
  if (recorded != nullptr) {
    *recorded = {{"algo", settings.algo}};
    recorded->update(options);
  }
  return strategy;
}

std::int64_t NoiseTableSize(const StrategySettings& settings) {
  const OptionField& field = *GradientEsOptions::Description().Find("noise-table");
  const auto given = settings.values.find("noise-table");
  GradientEsOptions o;
  o.noise_table_size = std::get<std::int64_t>(
      field.Checked(given == settings.values.end() ? field.default_value : given->second));
  return o.ResolvedNoiseTableSize(settings.n);
}

std::shared_ptr<const NoiseTable> MakeNoiseTable(const StrategySettings& settings, int threads) {
  if (FindAlgorithm(settings.algo).family != AlgorithmFamily::kGradientEs) return nullptr;
  return NoiseTable::Shared(settings.seed, NoiseTableSize(settings), threads);
}

}  // namespace sges
