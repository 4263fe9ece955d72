#include "sges/es/self_guided_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>

#include "core/enum_names.h"
#include "core/validation.h"
#include "es/subspace_sizes.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/tall_product.h"

namespace sges {

namespace {
const internal::EnumNames<Exploration> kExplorations{
    "Exploration", {{Exploration::kFullSpace, "full"}, {Exploration::kComplement, "complement"}}};
const internal::EnumNames<Mixing> kMixings{"Mixing",
                                           {{Mixing::kChoose, "choose"}, {Mixing::kBlend, "blend"}}};
}  // namespace

std::string ToString(Exploration exploration) { return kExplorations.Name(exploration); }

Exploration ExplorationFromString(const std::string& text) {
  return kExplorations.Parse(text, "exploration");
}

std::string ToString(Mixing mixing) { return kMixings.Name(mixing); }

Mixing MixingFromString(const std::string& text) { return kMixings.Parse(text, "mixing"); }

const OptionsDescription<SelfGuidedOptions>& SelfGuidedOptions::Description() {
  using O = SelfGuidedOptions;
  static const auto d =
      internal::SubspaceDescription<O>("SelfGuidedOptions", internal::kSubspaceDoc, internal::kWarmupDoc)
          .AddChoice(&O::exploration, "exploration", "exploration",
                     "Non-subspace draws: full (N(0, I)) or complement (N(0, I - U U^T))", kExplorations.type,
                     kExplorations.values)
          .Nest(&O::alpha, "alpha", AlphaRuleOptions::Description())
          .AddChoice(&O::mixing, "mixing", "mixing",
                     "How a direction uses the subspace: choose (the paper) or blend (the authors' Swimmer)",
                     kMixings.type, kMixings.values)
          .Add(&O::feedback_lag, "feedback_lag", "feedback-lag",
               "Draw with the subspace and alpha of one iteration earlier (the authors' RL workers)");
  return d;
}

bool SelfGuidedOptions::IsValid(int n, Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (!internal::SubspaceSizesValid(subspace_dim, warmup, n, fail)) return false;
  if (mixing == Mixing::kBlend && exploration != Exploration::kFullSpace) {
    return fail("exploration", ToString(exploration),
                "must be full with mixing = blend (it takes its other part from the full space)");
  }
  if (Refusal r; !alpha.IsValid(&r)) return fail(Refusal{"alpha." + r.field, r.key, r.value, r.reason});
  return true;
}

SelfGuidedSampler::SelfGuidedSampler(int n, const SelfGuidedOptions& options)
    : n_(n),
      options_(internal::Validated("SelfGuidedOptions", options, n)),
      archive_(n, options.subspace_dim),
      alpha_(options.alpha.alpha0),
      lagged_archive_(n, options.subspace_dim),
      lagged_alpha_(options.alpha.alpha0),
      previous_best_(std::numeric_limits<double>::quiet_NaN()) {}

bool SelfGuidedSampler::subspace_active() const {
  return observed_ >= options_.warmup && archive_.rank() > 0;
}

bool SelfGuidedSampler::drawing_from_subspace() const {
  if (!options_.feedback_lag) return subspace_active();
  return lagged_observed_ >= options_.warmup && lagged_archive_.rank() > 0;
}

const GradientArchive& SelfGuidedSampler::drawing_archive() const {
  return options_.feedback_lag ? lagged_archive_ : archive_;
}

double SelfGuidedSampler::drawing_alpha() const { return options_.feedback_lag ? lagged_alpha_ : alpha_; }

void SelfGuidedSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  CheckSampleRequest(request, n_);
  const TableSlices slices(request, n_);
  const bool blend = options_.mixing == Mixing::kBlend;
  if (!drawing_from_subspace() || (blend && drawing_alpha() < 0.01)) {
    AppendFullSpaceDirections(request, slices, n_, out);
    return;
  }
  if (blend) {
    SampleBlend(request, slices, out);
    return;
  }
  const GradientArchive& archive = drawing_archive();
  const double alpha = drawing_alpha();
  const int r = archive.rank();
  const int first = out->size();
  const bool complement = options_.exploration == Exploration::kComplement;
  z_.resize(r, request.count);
  std::vector<const double*> complement_src;
  sub_src_.clear();
  int num_sub = 0;
  for (int i = 0; i < request.count; ++i) {
    const std::uint64_t index = request.first_index + static_cast<std::uint64_t>(i);
    Rng rng(request.seed, request.domain, request.stream, index);
    if (rng.Uniform() < alpha) {
      // z is the first r entries of the direction's own slice, which a subspace draw does not otherwise
      // use, instead of r ziggurat normals per direction (74 -> 68 ms for the paper's Sphere run). The
      // copy waits until every slice has been asked for, so that the cache misses overlap.
      sub_src_.push_back(slices(index));
      for (int j = 0; j < r; j += 8) __builtin_prefetch(sub_src_.back() + j);
      ++num_sub;
      out->raw.push_back(nullptr);
      out->scale.push_back(0.0);
      out->origin.push_back(Origin::kSubspace);
    } else if (complement) {
      complement_src.push_back(slices(index));
      out->raw.push_back(nullptr);
      out->scale.push_back(0.0);
      out->origin.push_back(Origin::kComplement);
    } else {
      AppendFullSpaceDirection(slices(index), request, n_, out);
    }
  }
  const int num_comp = static_cast<int>(complement_src.size());
  if (num_sub + num_comp == 0) return;
  for (int j = 0; j < num_sub; ++j) z_.col(j) = Eigen::Map<const Eigen::VectorXd>(sub_src_[j], r);

  const auto g = archive.columns().leftCols(archive.size());
  const Eigen::MatrixXd& c = archive.coefficients();
  // The buffer only grows: the number of computed directions changes every iteration.
  if (out->buffer.rows() != n_ || out->buffer.cols() < num_sub + num_comp) {
    out->buffer.resize(n_, std::max<Eigen::Index>(request.count, num_sub + num_comp));
  }
  if (num_sub > 0) {
    w_.noalias() = c * z_.leftCols(num_sub);
    MultiplyTall(g, w_, out->buffer.leftCols(num_sub));
  }
  if (num_comp > 0) {
    auto e = out->buffer.middleCols(num_sub, num_comp);
    for (int j = 0; j < num_comp; ++j) e.col(j) = Eigen::Map<const Eigen::VectorXd>(complement_src[j], n_);
    const Eigen::MatrixXd coords = c * (c.transpose() * (g.transpose() * e));
    e.noalias() -= g * coords;
  }

  const double sub_scale = std::sqrt(static_cast<double>(n_) / r);
  const double comp_scale = std::sqrt(static_cast<double>(n_) / (n_ - r));
  const bool exact = request.normalization == Normalization::kExactNorm;
  int next_sub = 0, next_comp = num_sub;
  for (int i = first; i < out->size(); ++i) {
    if (out->origin[i] == Origin::kFullSpace) continue;
    const int col = out->origin[i] == Origin::kSubspace ? next_sub++ : next_comp++;
    out->raw[i] = out->buffer.col(col).data();
    if (exact) {
      out->scale[i] = std::sqrt(static_cast<double>(n_)) / out->buffer.col(col).norm();
    } else {
      out->scale[i] = out->origin[i] == Origin::kSubspace ? sub_scale : comp_scale;
    }
  }
}

void SelfGuidedSampler::SampleBlend(const SampleRequest& request, const TableSlices& slices,
                                    DirectionSet* out) {
  const GradientArchive& archive = drawing_archive();
  const double alpha = drawing_alpha();
  const int r = archive.rank();
  // z comes from the direction's own stream, not its table slice: the slice is the full-space part v.
  z_.resize(r, request.count);
  for (int i = 0; i < request.count; ++i) {
    Rng rng(request.seed, request.domain, request.stream,
            request.first_index + static_cast<std::uint64_t>(i));
    rng.FillNormal(std::span<double>(z_.col(i).data(), static_cast<size_t>(r)));
  }
  if (out->buffer.rows() != n_ || out->buffer.cols() < request.count) out->buffer.resize(n_, request.count);
  auto u = out->buffer.leftCols(request.count);
  w_.noalias() = archive.coefficients() * z_;
  MultiplyTall(archive.columns().leftCols(archive.size()), w_, u);
  const double root_n = std::sqrt(static_cast<double>(n_));
  for (int i = 0; i < request.count; ++i) {
    const Eigen::Map<const Eigen::VectorXd> v(slices(request.first_index + static_cast<std::uint64_t>(i)),
                                              n_);
    auto d = u.col(i);
    d = (alpha / d.norm()) * d + ((1.0 - alpha) / v.norm()) * v;
    out->raw.push_back(d.data());
    out->scale.push_back(root_n / d.norm());
    out->origin.push_back(Origin::kSubspace);
  }
}

void SelfGuidedSampler::ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const {
  if (!drawing_from_subspace()) return;
  if (options_.mixing == Mixing::kBlend) {
    throw std::invalid_argument("SelfGuidedSampler: inverse_covariance has no Sigma^-1 for mixing = blend");
  }
  const GradientArchive& archive = drawing_archive();
  const double r = archive.rank();
  const double cs = n_ / r;  // variance of a subspace draw along each basis vector
  const double a = drawing_alpha();
  if (options_.exploration == Exploration::kComplement) {
    const double cc = n_ / (n_ - r);
    v /= origin == Origin::kSubspace ? a * cs : (1.0 - a) * cc;
    return;
  }
  // Sigma = a cs U U^T + (1 - a) I.
  const double in = 1.0 / (a * cs + 1.0 - a);
  if (origin == Origin::kSubspace) {
    v *= in;
    return;
  }
  Eigen::VectorXd coords(archive.rank());
  archive.ProjectCoordinates(v, coords);
  const Eigen::VectorXd pv = archive.columns().leftCols(archive.size()) * (archive.coefficients() * coords);
  v = pv * in + (v - pv) / (1.0 - a);
}

void SelfGuidedSampler::Observe(const SamplerFeedback& feedback) {
  const bool drew_from_subspace = drawing_from_subspace();
  if (options_.feedback_lag) {  // the next iteration draws from the state this one began with
    lagged_archive_ = archive_;
    lagged_alpha_ = alpha_;
    lagged_observed_ = observed_;
  }
  if (options_.mixing == Mixing::kBlend) {
    double best = std::numeric_limits<double>::quiet_NaN();
    for (double v : feedback.best_of_pair) {
      if (std::isfinite(v) && !(v >= best)) best = v;
    }
    if (drew_from_subspace && std::isfinite(best) && std::isfinite(previous_best_)) {
      alpha_ = UpdateAlphaOnProgress(alpha_, best < previous_best_, options_.alpha);
    }
    if (std::isfinite(best)) previous_best_ = best;
  } else if (drew_from_subspace) {
    double sub_sum = 0.0, other_sum = 0.0;
    int sub_count = 0, other_count = 0;
    for (int i = 0; i < feedback.directions->size(); ++i) {
      const double v = feedback.best_of_pair[i];
      if (!std::isfinite(v)) continue;
      if (feedback.directions->origin[i] == Origin::kSubspace) {
        sub_sum += v;
        ++sub_count;
      } else {
        other_sum += v;
        ++other_count;
      }
    }
    std::optional<double> sub, other;
    if (sub_count > 0) sub = sub_sum / sub_count;
    if (other_count > 0) other = other_sum / other_count;
    alpha_ = UpdateAlpha(alpha_, sub, other, options_.alpha);
  }
  archive_.Push(*feedback.estimate);
  ++observed_;
}

void SelfGuidedSampler::SaveState(nlohmann::json* state) const {
  nlohmann::json archive;
  archive_.SaveState(&archive);
  *state = {{"alpha", alpha_}, {"observed", observed_}, {"archive", archive}};
  if (options_.feedback_lag) {
    nlohmann::json lagged;
    lagged_archive_.SaveState(&lagged);
    (*state)["lagged"] = {{"alpha", lagged_alpha_}, {"observed", lagged_observed_}, {"archive", lagged}};
  }
  if (options_.mixing == Mixing::kBlend) {
    (*state)["previous_best"] = std::isfinite(previous_best_) ? nlohmann::json(previous_best_) : nullptr;
  }
}

namespace {

// Reads an (alpha, observed, archive) triple into copies; throws std::invalid_argument if it does not fit.
void LoadGuide(const nlohmann::json& state, const char* what, double* alpha, std::int64_t* observed,
               GradientArchive* archive) {
  *alpha = state.at("alpha").get<double>();
  *observed = JsonCounter(state.at("observed"));
  // alpha starts at alpha0 and moves between alpha_min and alpha_max, all three in (0, 1).
  if (!(*alpha > 0.0 && *alpha < 1.0)) {
    throw std::invalid_argument(std::string("SelfGuidedSampler: saved ") + what + "alpha = " + Str(*alpha) +
                                " must be in (0, 1)");
  }
  if (*observed < 0) {
    throw std::invalid_argument(std::string("SelfGuidedSampler: saved ") + what +
                                "observed = " + Str(*observed) + " must be >= 0");
  }
  archive->LoadState(state.at("archive"));
  CheckArchiveMatchesObserved("SelfGuidedSampler", *archive, *observed);
}

}  // namespace

void SelfGuidedSampler::LoadState(const nlohmann::json& state) {
  DirectionSampler::LoadState(state);
  // Loaded into copies: a state that does not fit changes nothing.
  double alpha;
  std::int64_t observed;
  GradientArchive archive = archive_;
  LoadGuide(state, "", &alpha, &observed, &archive);
  double lagged_alpha = lagged_alpha_;
  std::int64_t lagged_observed = lagged_observed_;
  GradientArchive lagged_archive = lagged_archive_;
  if (options_.feedback_lag) {
    LoadGuide(state.at("lagged"), "lagged ", &lagged_alpha, &lagged_observed, &lagged_archive);
    if (lagged_observed + 1 != observed && !(observed == 0 && lagged_observed == 0)) {
      throw std::invalid_argument("SelfGuidedSampler: saved lagged observed = " + Str(lagged_observed) +
                                  " must be one below observed = " + Str(observed));
    }
  }
  double previous_best = previous_best_;
  if (options_.mixing == Mixing::kBlend) {
    const nlohmann::json& p = state.at("previous_best");
    previous_best = p.is_null() ? std::numeric_limits<double>::quiet_NaN() : p.get<double>();
    if (!p.is_null() && !std::isfinite(previous_best)) {
      throw std::invalid_argument("SelfGuidedSampler: saved previous_best = " + Str(previous_best) +
                                  " must be finite or null");
    }
  }
  archive_ = std::move(archive);
  alpha_ = alpha;
  observed_ = observed;
  lagged_archive_ = std::move(lagged_archive);
  lagged_alpha_ = lagged_alpha;
  lagged_observed_ = lagged_observed;
  previous_best_ = previous_best;
}

}  // namespace sges
