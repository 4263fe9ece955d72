#include "sges/es/guided_sampler.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "core/validation.h"
#include "es/buffer_directions.h"
#include "es/subspace_sizes.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/tall_product.h"

namespace sges {

const OptionsDescription<GuidedOptions>& GuidedOptions::Description() {
  using O = GuidedOptions;
  static const auto d =
      internal::SubspaceDescription<O>("GuidedOptions", internal::kSubspaceDoc, internal::kWarmupDoc)
          .Add(&O::isotropic_weight, "isotropic_weight", "ges-isotropic-weight",
               "Guided ES: weight a of the isotropic part (1 - a goes to the subspace)",
               NumberRange::Closed(0, 1))
          .Alias("ges-alpha");
  return d;
}

bool GuidedOptions::IsValid(int n, Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  return internal::SubspaceSizesValid(subspace_dim, warmup, n, fail);
}

GuidedSampler::GuidedSampler(int n, const GuidedOptions& options)
    : n_(n), options_(internal::Validated("GuidedOptions", options, n)), archive_(n, options.subspace_dim) {}

bool GuidedSampler::subspace_active() const {
  if (surrogates_) return surrogates_->rank() > 0;
  return observed_ >= options_.warmup && archive_.rank() > 0;
}

int GuidedSampler::subspace_rank() const { return subspace_active() ? guide().rank() : 0; }

double GuidedSampler::alpha() const { return subspace_active() ? 1.0 - options_.isotropic_weight : 0.0; }

Eigen::MatrixXd GuidedSampler::Basis() const {
  if (!subspace_active()) return Eigen::MatrixXd(n_, 0);
  return guide().Basis();
}

void GuidedSampler::SetSurrogates(const Eigen::Ref<const Eigen::MatrixXd>& g) {
  if (g.rows() != n_) {
    throw std::invalid_argument("GuidedSampler::SetSurrogates: surrogates have " +
                                Str(static_cast<int>(g.rows())) +
                                " rows, expected the dimension n = " + Str(n_));
  }
  if (!g.allFinite())
    throw std::invalid_argument("GuidedSampler::SetSurrogates: surrogates have non-finite entries");
  // Only the span matters: normalise each column so that the archive's relative rank tolerance compares
  // directions, not lengths. Zero columns carry no direction and are left out. The plain norm of a column
  // of ~1e-200 is 0 (it would be left out) and of ~1e200 is inf (pushed as zero): those take stableNorm.
  std::vector<int> used;
  std::vector<double> norms(static_cast<size_t>(g.cols()));
  for (int j = 0; j < g.cols(); ++j) {
    double norm = g.col(j).norm();
    if (!(norm > 1e-150 && norm < 1e150)) norm = g.col(j).stableNorm();
    norms[static_cast<size_t>(j)] = norm;
    if (norm > 0.0) used.push_back(j);
  }
  if (used.empty()) {
    surrogates_.reset();
    return;
  }
  auto archive = std::make_unique<GradientArchive>(n_, static_cast<int>(used.size()));
  for (int j : used) archive->Push(g.col(j) / norms[static_cast<size_t>(j)]);
  surrogates_ = std::move(archive);
}

void GuidedSampler::ClearSurrogates() { surrogates_.reset(); }

void GuidedSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  CheckSampleRequest(request, n_);
  if (options_.surrogates && request.domain == RngDomain::kDirection) {
    const Eigen::MatrixXd g = options_.surrogates(static_cast<std::int64_t>(request.stream));
    if (g.cols() > 0) {
      SetSurrogates(g);
    } else {
      ClearSurrogates();
    }
  }
  if (!subspace_active() || options_.isotropic_weight == 1.0) {
    AppendFullSpaceDirections(request, TableSlices(request, n_), n_, out);
    return;
  }
  const GradientArchive& guide = this->guide();
  const int r = guide.rank();
  const int m = request.count;
  const double a = options_.isotropic_weight;
  const double sub_scale = std::sqrt(static_cast<double>(n_) * (1.0 - a) / r);
  const double full_scale = std::sqrt(a);
  // All the noise of the m directions is one slice of the table, m (r + n) entries long (the slice of
  // that length TableSlices gives direction first_index, which never runs past the table's end): first Z
  // (r x m, column-major: direction i's z), then E (n x m, panel-major, see PanelOffset), so that the
  // iteration reads one run of the table in memory order. Only a slice longer than the table (or than
  // 2^31 - 1 entries) wraps: it starts anywhere in the table (the next first_index one slice length on,
  // modulo the size), and its entry q is table entry (start + q) mod size, through a copy.
  out->buffer.resize(n_, m);
  const std::int64_t size = request.table->size();
  const std::int64_t entries = static_cast<std::int64_t>(m) * (r + n_);
  const bool wraps = entries > std::min(size, std::int64_t{INT_MAX});
  const std::int64_t start =
      wraps ? TableSlices(request, 1).offset(request.first_index * static_cast<std::uint64_t>(entries % size))
            : TableSlices(request, static_cast<int>(entries)).offset(request.first_index);
  const double* z = request.table->data(start);
  if (wraps) {
    wrapped_.resize(static_cast<size_t>(entries));
    const double* table = request.table->data();
    for (std::int64_t q = 0; q < entries; ++q) wrapped_[q] = table[(start + q) % size];
    z = wrapped_.data();
  }
  const double* e = z + static_cast<std::int64_t>(m) * r;
  // buffer = full_scale * E + sub_scale * G (C Z), in one pass.
  w_.noalias() = sub_scale * (guide.coefficients() * Eigen::Map<const Eigen::MatrixXd>(z, r, m));
  MultiplyTallAdd(guide.columns().leftCols(guide.size()), w_, e, full_scale, out->buffer);
  internal::AppendBufferColumns(m, n_, request.normalization, out);
}

void GuidedSampler::ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const {
  if (!subspace_active() || options_.isotropic_weight == 1.0) return;
  // Cov(eps) = a I + b P_U with b = n (1 - a) / r, so Cov^-1 = (1/a) I + (1/(a + b) - 1/a) P_U; with a = 0
  // every direction lies in span(U) and the pseudo-inverse (1/b) P_U is used.
  const GradientArchive& guide = this->guide();
  const double a = options_.isotropic_weight;
  const double b = static_cast<double>(n_) * (1.0 - a) / guide.rank();
  Eigen::VectorXd coords(guide.rank());
  guide.ProjectCoordinates(v, coords);
  const Eigen::VectorXd pv = guide.columns().leftCols(guide.size()) * (guide.coefficients() * coords);
  if (a == 0.0) {
    v = pv / b;
    return;
  }
  v = v / a + (1.0 / (a + b) - 1.0 / a) * pv;
}

void GuidedSampler::Observe(const SamplerFeedback& feedback) {
  archive_.Push(*feedback.estimate);
  ++observed_;
}

void GuidedSampler::SaveState(nlohmann::json* state) const {
  nlohmann::json archive;
  archive_.SaveState(&archive);
  *state = {{"observed", observed_}, {"archive", archive}};
  if (surrogates_) {
    nlohmann::json surrogates;
    surrogates_->SaveState(&surrogates);
    (*state)["surrogates"] = surrogates;
  }
}

void GuidedSampler::LoadState(const nlohmann::json& state) {
  DirectionSampler::LoadState(state);
  const auto observed = JsonCounter(state.at("observed"));
  if (observed < 0) {
    throw std::invalid_argument("GuidedSampler: saved observed = " + Str(observed) + " must be >= 0");
  }
  // Loaded into copies first: a state that does not fit leaves the sampler as it was.
  GradientArchive archive = archive_;
  archive.LoadState(state.at("archive"));
  CheckArchiveMatchesObserved("GuidedSampler", archive, observed);
  std::unique_ptr<GradientArchive> surrogates;
  if (state.contains("surrogates")) {
    const auto& s = state.at("surrogates");
    surrogates = std::make_unique<GradientArchive>(n_, JsonInteger<int>(s.at("capacity")));
    surrogates->LoadState(s);
  }
  archive_ = std::move(archive);
  observed_ = observed;
  surrogates_ = std::move(surrogates);
}

}  // namespace sges
