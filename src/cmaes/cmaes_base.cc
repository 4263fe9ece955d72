#include "sges/cmaes/cmaes_base.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "core/validation.h"
#include "sges/core/finite.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/core/load_or_keep.h"
#include "sges/core/rng.h"
#include "sges/core/saved_state.h"
#include "state_json.h"

namespace sges {

using cmaes_internal::ToJson;
using cmaes_internal::VectorFromJson;

CmaesBase::CmaesBase(const std::string& who, Eigen::VectorXd x0, const CmaesOptions& options,
                     CovarianceScale scale)
    : who_(who), options_(options), mean_(std::move(x0)) {
  const int n = static_cast<int>(mean_.size());
  if (n < 1) throw std::invalid_argument(who_ + ": x0 is empty");
  if (!mean_.allFinite()) throw std::invalid_argument(who_ + ": x0 has non-finite entries");
  internal::Validated("CmaesOptions", options_, n);
  if (options_.restart.restarts != RestartKind::kNone) {
    throw OptionError("CmaesOptions",
                      Refusal{"restart.restarts", "restarts", ToString(options_.restart.restarts),
                              "is not done by " + who_ + " itself (MakeCmaes or MakeSepCmaes build the " +
                                  "RestartingCmaes that restarts it)"});
  }
  box_ = Box(options_.bounds, n, BoxRepair::kTransformation);
  if (box_.bounded()) {
    box_.Genotype(mean_);
    UpdatePhenotype();
  }
  const int lambda = options_.ResolvedPopulation(n);
  params_ = CmaesParameters::Make(n, lambda, options_.active, scale(n));
  sigma_ = options_.ResolvedSigma0(n);
  p_sigma_ = Eigen::VectorXd::Zero(n);
  p_c_ = Eigen::VectorXd::Zero(n);
  z_.resize(n, lambda);
  y_.resize(n, lambda);
  z_w_.resize(n);
  y_w_.resize(n);
  white_.resize(n);
  update_.order.resize(static_cast<size_t>(lambda));
  update_.weight.resize(static_cast<size_t>(lambda));
}

const CandidateBatch& CmaesBase::Ask() {
  const int n = dimension();
  const int lambda = params_.lambda;
  for (int i = 0; i < lambda; ++i) {
    Rng rng(options_.seed, RngDomain::kStrategy, static_cast<std::uint64_t>(iteration_),
            static_cast<std::uint64_t>(i));
    rng.FillNormal(std::span<double>(z_.col(i).data(), static_cast<size_t>(n)));
  }
  Transform(z_, &y_);
  batch_.Clear();
  batch_.center = &mean_;
  batch_.box = box_.bounded() ? &box_ : nullptr;
  batch_.iteration = static_cast<std::uint64_t>(iteration_);
  for (int i = 0; i < lambda; ++i) {
    batch_.directions.push_back(y_.col(i).data());
    batch_.direction_of.push_back(i);
    batch_.coefficient.push_back(sigma_);
    batch_.pair_of.push_back(static_cast<std::uint32_t>(i));
  }
  asked_ = true;
  return batch_;
}

void CmaesBase::Tell(std::span<const double> values) {
  if (!asked_) throw std::logic_error(who_ + "::Tell called without a matching Ask");
  const int lambda = params_.lambda;
  if (static_cast<int>(values.size()) != lambda) {
    throw std::invalid_argument(who_ + "::Tell: got " + Str(static_cast<int>(values.size())) +
                                " values for " + Str(lambda) + " candidates");
  }
  asked_ = false;
  // Rank: finite values ascending, then every NaN or infinity (worst), ties by candidate index.
  std::vector<int>& order = update_.order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const bool fa = std::isfinite(values[a]), fb = std::isfinite(values[b]);
    if (fa && fb) return values[a] < values[b];
    return fa && !fb;
  });
  if (!std::isfinite(values[order[0]])) {
    // Nothing to select from: leave the distribution as it is and draw anew next time.
    ++iteration_;
    return;
  }

  const int n = dimension();
  const CmaesParameters& p = params_;
  z_w_.setZero();
  y_w_.setZero();
  for (int r = 0; r < p.mu; ++r) {
    z_w_.noalias() += p.weights[r] * z_.col(order[r]);
    y_w_.noalias() += p.weights[r] * y_.col(order[r]);
  }
  mean_.noalias() += (p.c_m * sigma_) * y_w_;
  UpdatePhenotype();

  Whiten(z_w_, &white_);
  p_sigma_ = (1.0 - p.c_sigma) * p_sigma_ + std::sqrt(p.c_sigma * (2.0 - p.c_sigma) * p.mu_eff) * white_;
  const double ps_norm = p_sigma_.norm();
  const double generations = static_cast<double>(iteration_ + 1);
  const double ps_correction = std::sqrt(1.0 - std::pow(1.0 - p.c_sigma, 2.0 * generations));
  h_sigma_ = ps_norm / ps_correction < (1.4 + 2.0 / (n + 1.0)) * p.chi_n;
  p_c_ = (1.0 - p.c_c) * p_c_;
  if (h_sigma_) p_c_.noalias() += std::sqrt(p.c_c * (2.0 - p.c_c) * p.mu_eff) * y_w_;

  const double delta_h = h_sigma_ ? 0.0 : p.c_c * (2.0 - p.c_c);
  update_.decay = 1.0 + p.c1 * delta_h - p.c1 - p.c_mu * p.weight_sum;
  update_.c1 = p.c1;
  update_.p_c = &p_c_;
  update_.y = &y_;
  for (int r = 0; r < lambda; ++r) {
    double w = p.c_mu * p.weights[r];
    if (w < 0.0) w *= n / z_.col(order[r]).squaredNorm();  // w° = w n / ||C^{-1/2} y||^2
    update_.weight[r] = w;
  }
  UpdateCovariance(update_);

  sigma_ *= std::exp((p.c_sigma / p.d_sigma) * (ps_norm / p.chi_n - 1.0));
  ++iteration_;
  EndIteration(iteration_);
}

void CmaesBase::UpdatePhenotype() {
  if (!box_.bounded()) return;
  phenotype_ = mean_;
  box_.Repair(phenotype_);
}

StrategyInfo CmaesBase::info() const {
  StrategyInfo info;
  info.sigma = sigma_;
  info.num_directions = params_.lambda;
  return info;
}

std::string CmaesBase::StopReason() const {
  const double limit = options_.max_condition;
  const double condition = condition_number();
  // pycma's test, D_max > sqrt(tolconditioncov) D_min, squared; a NaN condition number (0 / 0 or inf / inf
  // from underflowed or overflowed variances) does not stop, as in pycma.
  if (limit == 0.0 || !(condition > limit)) return {};
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", condition);
  return who_ + ": condition number of C " + text + " > max_condition " + Str(limit) + " at iteration " +
         Str(condition_iteration());
}

void CmaesBase::SaveState(nlohmann::json* state) const {
  nlohmann::json model;
  SaveModel(&model);
  *state = {{"strategy", name()},           {"seed", options_.seed},     {"dimension", dimension()},
            {"population", params_.lambda}, {"active", options_.active}, {"iteration", iteration_},
            {"mean", ToJson(mean_)},        {"sigma", sigma_},           {"p_sigma", ToJson(p_sigma_)},
            {"p_c", ToJson(p_c_)},          {"h_sigma", h_sigma_},       {"model", model}};
}

void CmaesBase::LoadState(const nlohmann::json& state) {
  LoadOrKeep(
      state, who_, [this](nlohmann::json* backup) { SaveState(backup); },
      [this](const nlohmann::json& s) { LoadStateUnchecked(s); });
}

void CmaesBase::LoadStateUnchecked(const nlohmann::json& state) {
  internal::RequireSavedStrategy(state, who_, name());
  internal::RequireSavedSeed(state, who_, options_.seed);
  const int n = internal::RequireSavedDimension(state, who_, dimension());
  const int lambda = JsonInteger<int>(state.at("population"));
  if (lambda != params_.lambda) {
    throw std::invalid_argument(who_ + ": state has population " + Str(lambda) + ", expected " +
                                Str(params_.lambda));
  }
  if (state.at("active").get<bool>() != options_.active) {
    throw std::invalid_argument(who_ +
                                ": state has active = " + std::string(options_.active ? "false" : "true") +
                                ", the options say otherwise");
  }
  Eigen::VectorXd mean = VectorFromJson(state, "mean", n, who_);
  Eigen::VectorXd p_sigma = VectorFromJson(state, "p_sigma", n, who_);
  Eigen::VectorXd p_c = VectorFromJson(state, "p_c", n, who_);
  const auto iteration = JsonCounter(state.at("iteration"));
  if (iteration < 0)
    throw std::invalid_argument(who_ + ": saved iteration = " + Str(iteration) + " must be >= 0");
  // sigma0 > 0 is multiplied by exp(x) with x >= -c_sigma / d_sigma > -1/2 every iteration: sigma never
  // reaches 0 (nor NaN), but can overflow to +inf on an objective unbounded below, and a run saves it so.
  const double sigma = state.at("sigma").get<double>();
  if (!(sigma > 0.0)) throw std::invalid_argument(who_ + ": saved sigma = " + Str(sigma) + " must be > 0");
  const bool h_sigma = state.at("h_sigma").get<bool>();
  // The mean is not checked: sigma or C overflowing makes it infinite or NaN, and a run saves it so.
  // p_sigma is a decayed sum of whitened samples, B z or z, with |B| <= 1 and |z| < 15 (the ziggurat's
  // tail): always finite. p_c is a decayed sum of samples y: finite while y was.
  RequireFinite(who_ + ": saved p_sigma", {p_sigma.data(), static_cast<std::size_t>(n)},
                " (a decayed sum of finite whitened samples)");
  LoadModel(state.at("model"), iteration);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(p_c[i]) && SampledFinitely(i)) {
      throw std::invalid_argument(who_ + ": saved p_c[" + Str(i) + "] = " + Str(p_c[i]) +
                                  " must be finite (a decayed sum of samples whose entry " + Str(i) +
                                  " was finite)");
    }
  }
  mean_ = std::move(mean);
  UpdatePhenotype();
  p_sigma_ = std::move(p_sigma);
  p_c_ = std::move(p_c);
  sigma_ = sigma;
  h_sigma_ = h_sigma;
  iteration_ = iteration;
  asked_ = false;
}

}  // namespace sges
