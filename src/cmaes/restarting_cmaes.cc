#include "sges/cmaes/restarting_cmaes.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "core/validation.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/finite.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/core/load_or_keep.h"
#include "sges/core/rng.h"
#include "sges/core/saved_state.h"
#include "state_json.h"

namespace sges {
namespace {

// The largest population a restart may have: n x lambda samples must stay addressable, and lambda an int.
constexpr double kMaxPopulation = 1 << 30;

// The draws of restart r: b = 0 its seed, 1 BIPOP's two uniform numbers, 2 its starting point.
Rng RestartRng(std::uint64_t seed, int restart, std::uint64_t draw) {
  return Rng(seed, RngDomain::kRestart, static_cast<std::uint64_t>(restart), draw);
}

// The options, checked, and refused unless they ask for restarts.
const CmaesOptions& Checked(const CmaesOptions& options, const Eigen::VectorXd& x0) {
  internal::Validated("CmaesOptions", options, static_cast<int>(x0.size()));
  if (options.restart.restarts == RestartKind::kNone) {
    throw OptionError("CmaesOptions", Refusal{"restart.restarts", "restarts", "none",
                                              "must be ipop or bipop for RestartingCmaes"});
  }
  if (x0.size() < 1) throw std::invalid_argument("RestartingCmaes: x0 is empty");
  return options;
}

}  // namespace

RestartingCmaes::RestartingCmaes(Eigen::VectorXd x0, const CmaesOptions& options, CmaesModel model)
    : options_(Checked(options, x0)),
      model_(model),
      x0_(std::move(x0)),
      lambda_def_(options_.ResolvedPopulation(static_cast<int>(x0_.size()))),
      sigma0_def_(options_.ResolvedSigma0(static_cast<int>(x0_.size()))),
      rules_(static_cast<int>(x0_.size()), lambda_def_, sigma0_def_) {
  std::string why;
  Start(*Plan({}, &why));
}

std::string RestartingCmaes::name() const {
  const std::string kind = options_.restart.restarts == RestartKind::kIpop ? "ipop-" : "bipop-";
  return kind + (model_ == CmaesModel::kFull ? "cmaes" : "sep-cmaes");
}

int RestartingCmaes::SmallPopulation(int lambda_def, int lambda_large, double u) {
  const double base = 0.5 * lambda_large / lambda_def;
  const double lambda = std::floor(lambda_def * std::pow(base, u * u));
  return std::max(2, static_cast<int>(lambda));
}

double RestartingCmaes::SmallSigma0(double sigma0, double u) { return sigma0 * std::pow(10.0, -2.0 * u); }

std::array<double, 2> RestartingCmaes::BipopDraws(std::uint64_t seed, int restart) {
  Rng rng = RestartRng(seed, restart, 1);
  const double u_lambda = rng.Uniform();
  const double u_sigma = rng.Uniform();
  return {u_lambda, u_sigma};
}

std::optional<RestartRun> RestartingCmaes::Plan(const std::vector<RestartRun>& prior,
                                                std::string* why) const {
  RestartRun next;
  next.restart = static_cast<int>(prior.size());
  next.sigma0 = sigma0_def_;
  if (prior.empty()) {
    next.regime = RestartRegime::kFirst;
    next.population = lambda_def_;
    return next;
  }
  const int max_restarts = options_.restart.max_restarts;
  if (max_restarts > 0 && next.restart > max_restarts) {
    *why = "no restart: max_restarts = " + Str(max_restarts) + " done";
    return std::nullopt;
  }
  std::int64_t large_evaluations = 0, small_evaluations = 0;
  int large_runs = 0;
  const RestartRun* latest_large = nullptr;
  for (const RestartRun& r : prior) {
    if (r.regime == RestartRegime::kLarge) {
      large_evaluations += r.evaluations;
      ++large_runs;
      latest_large = &r;
    } else if (r.regime == RestartRegime::kSmall) {
      small_evaluations += r.evaluations;
    }
  }
  // small < large implies a large run before (run 0 counts for neither).
  if (options_.restart.restarts == RestartKind::kBipop && small_evaluations < large_evaluations &&
      latest_large != nullptr) {
    const auto u = BipopDraws(options_.seed, next.restart);
    next.regime = RestartRegime::kSmall;
    next.population = SmallPopulation(lambda_def_, latest_large->population, u[0]);
    next.sigma0 = SmallSigma0(sigma0_def_, u[1]);
    next.max_evaluations = latest_large->evaluations / 2;
    return next;
  }
  const double lambda = std::floor(lambda_def_ * std::pow(options_.restart.increase_factor, large_runs + 1));
  if (!(lambda <= kMaxPopulation)) {
    *why = "no restart: the next population " + Str(lambda) + " would exceed 2^30";
    return std::nullopt;
  }
  next.regime = RestartRegime::kLarge;
  next.population = static_cast<int>(lambda);
  return next;
}

std::unique_ptr<CmaesBase> RestartingCmaes::Build(const RestartRun& run) const {
  CmaesOptions o = options_;
  o.restart = RestartOptions{};
  o.population = run.population;
  o.sigma0 = run.sigma0;
  Eigen::VectorXd start = x0_;
  if (run.restart > 0) {
    o.seed = RestartRng(options_.seed, run.restart, 0).NextU64();
    const double spread = options_.restart.spread;
    if (spread > 0.0) {
      Rng rng = RestartRng(options_.seed, run.restart, 2);
      for (Eigen::Index i = 0; i < start.size(); ++i) start[i] += spread * (2.0 * rng.Uniform() - 1.0);
    }
  }
  if (model_ == CmaesModel::kFull) return std::make_unique<Cmaes>(std::move(start), o);
  return std::make_unique<SepCmaes>(std::move(start), o);
}

CmaesRunView RestartingCmaes::View() const {
  CmaesRunView view;
  view.mean = &run_->current();
  view.sigma = run_->sigma();
  view.p_c = &run_->covariance_path();
  if (model_ == CmaesModel::kFull) {
    const auto& full = static_cast<const Cmaes&>(*run_);
    view.variances = full.variances();
    view.axes = &full.eigenvectors();
    view.axis_lengths = full.axis_lengths();
  } else {
    view.variances = static_cast<const SepCmaes&>(*run_).variances();
    view.axis_lengths = view.variances.cwiseSqrt();
  }
  return view;
}

std::string RestartingCmaes::Verdict() const {
  const RestartRun& run = runs_.back();
  if (run.iterations == 0) return {};  // the rules judge a run by its Tells
  std::string reason = run_->StopReason();
  if (!reason.empty()) return reason;
  if (run.max_evaluations > 0 && run.evaluations >= run.max_evaluations) {
    return "small-regime budget: " + Str(run.evaluations) + " evaluations >= " + Str(run.max_evaluations) +
           ", half of those of the latest large run";
  }
  return rules_.Reason(View());
}

void RestartingCmaes::Start(RestartRun run) {
  run.first_iteration = iteration_;
  run_ = Build(run);
  rules_ = RestartStopRules(dimension(), run.population, run.sigma0);
  runs_.push_back(std::move(run));
}

const CandidateBatch& RestartingCmaes::Ask() {
  batch_ = run_->Ask();
  batch_.iteration = static_cast<std::uint64_t>(iteration_);  // distinct evaluation keys across runs
  return batch_;
}

void RestartingCmaes::Tell(std::span<const double> values) {
  run_->Tell(values);  // throws with nothing changed
  RestartRun& run = runs_.back();
  ++iteration_;
  ++run.iterations;
  run.evaluations += static_cast<std::int64_t>(values.size());
  rules_.Record(values);
  verdict_ = Verdict();
  if (verdict_.empty()) return;
  std::string why;
  if (auto next = Plan(runs_, &why)) {
    runs_.back().stop = verdict_;
    verdict_.clear();
    Start(std::move(*next));
  }
}

std::string RestartingCmaes::StopReason() const {
  if (verdict_.empty()) return {};
  std::string why;
  Plan(runs_, &why);
  return name() + ": run " + Str(runs_.back().restart) + " stopped (" + verdict_ + "), " + why;
}

void RestartingCmaes::SaveState(nlohmann::json* state) const {
  nlohmann::json runs = nlohmann::json::array();
  for (const RestartRun& r : runs_) {
    runs.push_back({{"restart", r.restart},
                    {"regime", ToString(r.regime)},
                    {"population", r.population},
                    {"sigma0", r.sigma0},
                    {"first_iteration", r.first_iteration},
                    {"iterations", r.iterations},
                    {"evaluations", r.evaluations},
                    {"max_evaluations", r.max_evaluations},
                    {"stop", r.stop}});
  }
  nlohmann::json run, rules;
  run_->SaveState(&run);
  rules_.Save(&rules);
  *state = {{"strategy", name()},
            {"seed", options_.seed},
            {"dimension", dimension()},
            {"iteration", iteration_},
            {"x0", cmaes_internal::ToJson(x0_)},
            {"runs", std::move(runs)},
            {"run", std::move(run)},
            {"stop_rules", std::move(rules)}};
}

void RestartingCmaes::LoadState(const nlohmann::json& state) {
  LoadOrKeep(
      state, name(), [this](nlohmann::json* backup) { SaveState(backup); },
      [this](const nlohmann::json& s) { LoadStateUnchecked(s); });
}

void RestartingCmaes::LoadStateUnchecked(const nlohmann::json& state) {
  const std::string who = name();
  internal::RequireSavedStrategy(state, who, who);
  internal::RequireSavedSeed(state, who, options_.seed);
  const int n = internal::RequireSavedDimension(state, who, dimension());
  Eigen::VectorXd x0 = cmaes_internal::VectorFromJson(state, "x0", n, who);
  RequireFinite(who + ": saved x0", {x0.data(), static_cast<std::size_t>(n)});
  const nlohmann::json& saved = state.at("runs");
  if (!saved.is_array() || saved.empty())
    throw std::invalid_argument(who + ": saved runs must be a non-empty list");
  // Every run must be the one the runs before it plan: population, sigma0, regime and budget follow from
  // them.
  std::vector<RestartRun> runs;
  for (std::size_t i = 0; i < saved.size(); ++i) {
    const nlohmann::json& j = saved[i];
    const std::string at = who + ": saved run " + Str(static_cast<int>(i));
    std::string why;
    std::optional<RestartRun> planned = Plan(runs, &why);
    if (!planned) throw std::invalid_argument(at + " cannot follow the runs before it (" + why + ")");
    RestartRun r = *planned;
    if (JsonInteger<int>(j.at("restart")) != r.restart ||
        j.at("regime").get<std::string>() != ToString(r.regime) ||
        JsonInteger<int>(j.at("population")) != r.population || j.at("sigma0").get<double>() != r.sigma0 ||
        JsonCounter(j.at("max_evaluations")) != r.max_evaluations) {
      throw std::invalid_argument(at + " is not the run the ones before it start: expected restart " +
                                  Str(r.restart) + ", regime " + ToString(r.regime) + ", population " +
                                  Str(r.population) + ", sigma0 " + Str(r.sigma0) + ", max_evaluations " +
                                  Str(r.max_evaluations));
    }
    r.first_iteration = JsonCounter(j.at("first_iteration"));
    r.iterations = JsonCounter(j.at("iterations"));
    r.evaluations = JsonCounter(j.at("evaluations"));
    r.stop = j.at("stop").get<std::string>();
    const std::int64_t first = runs.empty() ? 0 : runs.back().first_iteration + runs.back().iterations;
    const bool last = i + 1 == saved.size();
    // iterations <= 2^53 / population keeps the product exact (and without overflow).
    if (r.first_iteration != first || r.iterations < (last ? 0 : 1) ||
        r.iterations > kMaxSavedCount / r.population || r.evaluations != r.iterations * r.population ||
        r.stop.empty() != last) {
      throw std::invalid_argument(at + ": first_iteration " + Str(r.first_iteration) + ", iterations " +
                                  Str(r.iterations) + ", evaluations " + Str(r.evaluations) + ", stop '" +
                                  r.stop + "' (expected first_iteration " + Str(first) +
                                  ", evaluations = population * iterations, and a stop for every run but "
                                  "the last)");
    }
    runs.push_back(std::move(r));
  }
  const RestartRun& current = runs.back();
  const std::int64_t iteration = JsonCounter(state.at("iteration"));
  if (iteration != current.first_iteration + current.iterations) {
    throw std::invalid_argument(who + ": saved iteration = " + Str(iteration) + ", the runs add up to " +
                                Str(current.first_iteration + current.iterations));
  }
  std::unique_ptr<CmaesBase> run = Build(current);
  run->LoadState(state.at("run"));
  if (run->iteration() != current.iterations) {
    throw std::invalid_argument(who + ": the current run's state is at iteration " + Str(run->iteration()) +
                                ", its record says " + Str(current.iterations));
  }
  RestartStopRules rules(n, current.population, current.sigma0);
  rules.Load(state.at("stop_rules"), current.iterations);
  x0_ = std::move(x0);
  runs_ = std::move(runs);
  run_ = std::move(run);
  rules_ = std::move(rules);
  iteration_ = iteration;
  verdict_ = Verdict();
  std::string why;
  if (!verdict_.empty() && Plan(runs_, &why)) {
    throw std::invalid_argument(who + ": the saved run is stopped (" + verdict_ +
                                ") but not restarted, which no run leaves");
  }
}

std::unique_ptr<Strategy> MakeCmaes(Eigen::VectorXd x0, const CmaesOptions& options) {
  if (options.restart.restarts == RestartKind::kNone) return std::make_unique<Cmaes>(std::move(x0), options);
  return std::make_unique<RestartingCmaes>(std::move(x0), options, CmaesModel::kFull);
}

std::unique_ptr<Strategy> MakeSepCmaes(Eigen::VectorXd x0, const CmaesOptions& options) {
  if (options.restart.restarts == RestartKind::kNone)
    return std::make_unique<SepCmaes>(std::move(x0), options);
  return std::make_unique<RestartingCmaes>(std::move(x0), options, CmaesModel::kSeparable);
}

}  // namespace sges
