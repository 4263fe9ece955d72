#include "sges/es/self_guided_sampler.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/tall_product.h"

namespace sges {

std::string ToString(Exploration exploration) {
  switch (exploration) {
    case Exploration::kFullSpace:
      return "full";
    case Exploration::kComplement:
      return "complement";
  }
  return InvalidEnumName("Exploration", static_cast<int>(exploration));
}

Exploration ExplorationFromString(const std::string& text) {
  if (text == "full") return Exploration::kFullSpace;
  if (text == "complement") return Exploration::kComplement;
  throw std::invalid_argument("exploration: unknown value '" + text + "' (expected full or complement)");
}

bool SelfGuidedOptions::IsValid(int n, std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (subspace_dim < 1) return fail("subspace_dim (k) = " + Str(subspace_dim) + " must be >= 1");
  if (subspace_dim >= n) {
    return fail("subspace_dim (k) = " + Str(subspace_dim) + " must be < the dimension n = " + Str(n));
  }
  if (warmup < subspace_dim) {
    return fail("warmup (Tw) = " + Str(warmup) + " must be >= subspace_dim (k) = " + Str(subspace_dim));
  }
  if (exploration != Exploration::kFullSpace && exploration != Exploration::kComplement) {
    return fail("exploration = " + Str(static_cast<int>(exploration)) +
                " is not an Exploration (full or complement)");
  }
  return alpha.IsValid(why);
}

namespace {
const SelfGuidedOptions& Validated(const SelfGuidedOptions& options, int n) {
  std::string why;
  if (!options.IsValid(n, &why)) throw std::invalid_argument("SelfGuidedOptions: " + why);
  return options;
}
}  // namespace

SelfGuidedSampler::SelfGuidedSampler(int n, const SelfGuidedOptions& options)
    : n_(n),
      options_(Validated(options, n)),
      archive_(n, options.subspace_dim),
      alpha_(options.alpha.alpha0) {}

bool SelfGuidedSampler::subspace_active() const {
  return observed_ >= options_.warmup && archive_.rank() > 0;
}

void SelfGuidedSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  CheckSampleRequest(request, n_);
  const TableSlices slices(request, n_);
  if (!subspace_active()) {
    AppendFullSpaceDirections(request, slices, n_, out);
    return;
  }
  const int r = archive_.rank();
  const int first = out->size();
  const bool complement = options_.exploration == Exploration::kComplement;
  z_.resize(r, request.count);
  std::vector<const double*> complement_src;
  sub_src_.clear();
  int num_sub = 0;
  for (int i = 0; i < request.count; ++i) {
    const std::uint64_t index = request.first_index + static_cast<std::uint64_t>(i);
    Rng rng(request.seed, request.domain, request.stream, index);
    if (rng.Uniform() < alpha_) {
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

  const auto g = archive_.columns().leftCols(archive_.size());
  const Eigen::MatrixXd& c = archive_.coefficients();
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
    if (out->origin[i] == Origin::kFull) continue;
    const int col = out->origin[i] == Origin::kSubspace ? next_sub++ : next_comp++;
    out->raw[i] = out->buffer.col(col).data();
    if (exact) {
      out->scale[i] = std::sqrt(static_cast<double>(n_)) / out->buffer.col(col).norm();
    } else {
      out->scale[i] = out->origin[i] == Origin::kSubspace ? sub_scale : comp_scale;
    }
  }
}

void SelfGuidedSampler::ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const {
  if (!subspace_active()) return;
  const double r = archive_.rank();
  const double cs = n_ / r;  // variance of a subspace draw along each basis vector
  const double a = alpha_;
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
  Eigen::VectorXd coords(archive_.rank());
  archive_.ProjectCoordinates(v, coords);
  const Eigen::VectorXd pv =
      archive_.columns().leftCols(archive_.size()) * (archive_.coefficients() * coords);
  v = pv * in + (v - pv) / (1.0 - a);
}

void SelfGuidedSampler::Observe(const SamplerFeedback& feedback) {
  if (subspace_active()) {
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
}

void SelfGuidedSampler::LoadState(const nlohmann::json& state) {
  DirectionSampler::LoadState(state);
  const double alpha = state.at("alpha").get<double>();
  const auto observed = JsonCounter(state.at("observed"));
  // alpha starts at alpha0 and moves between alpha_min and alpha_max, all three in (0, 1).
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("SelfGuidedSampler: saved alpha = " + Str(alpha) + " must be in (0, 1)");
  }
  if (observed < 0) {
    throw std::invalid_argument("SelfGuidedSampler: saved observed = " + Str(observed) + " must be >= 0");
  }
  GradientArchive archive = archive_;  // loaded into a copy: a state that does not fit changes nothing
  archive.LoadState(state.at("archive"));
  CheckArchiveMatchesObserved("SelfGuidedSampler", archive, observed);
  archive_ = std::move(archive);
  alpha_ = alpha;
  observed_ = observed;
}

}  // namespace sges
