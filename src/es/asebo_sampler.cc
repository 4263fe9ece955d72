#include "sges/es/asebo_sampler.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "core/enum_names.h"
#include "core/validation.h"
#include "es/buffer_directions.h"
#include "es/subspace_sizes.h"
#include "sges/core/binary_exponent.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges {

namespace {
const internal::EnumNames<AseboRatio> kRatios{
    "AseboRatio", {{AseboRatio::kInOverOut, "in-over-out"}, {AseboRatio::kOutOverIn, "out-over-in"}}};
const internal::EnumNames<AseboComplement> kComplements{
    "AseboComplement", {{AseboComplement::kFullSpace, "full"}, {AseboComplement::kHistory, "history"}}};
}  // namespace

std::string ToString(AseboRatio ratio) { return kRatios.Name(ratio); }

AseboRatio AseboRatioFromString(const std::string& text) { return kRatios.Parse(text, "asebo ratio"); }

std::string ToString(AseboComplement complement) { return kComplements.Name(complement); }

AseboComplement AseboComplementFromString(const std::string& text) {
  return kComplements.Parse(text, "asebo complement");
}

const OptionsDescription<AseboSamplerOptions>& AseboSamplerOptions::Description() {
  using O = AseboSamplerOptions;
  static const auto d =
      internal::SubspaceDescription<O>("AseboSamplerOptions", "ASEBO: covariance memory k (decay 1 - 1/k)",
                                       "Warm-up iterations of plain ES before the PCA is used")
          .Add(&O::threshold, "threshold", "asebo-threshold",
               "ASEBO: share of the variance the kept components explain",
               NumberRange{.min = 0, .max = 1, .min_open = true})
          .Add(&O::min_components, "min_components", "asebo-min-components",
               "ASEBO: at least this many components", NumberRange::AtLeast(1))
          .Add(&O::isotropic_weight0, "isotropic_weight0", "asebo-isotropic-weight0",
               "ASEBO: isotropic weight a after the warm-up",
               NumberRange{.min = 0, .max = 1, .min_open = true})
          .Alias("asebo-alpha0")
          .AddChoice(&O::ratio, "ratio", "asebo-ratio",
                     "ASEBO: a from in-over-out (the SGES paper) or out-over-in (ASEBO)", kRatios.type,
                     kRatios.values)
          .AddChoice(&O::complement, "complement", "asebo-complement",
                     "ASEBO: 'out' of the subspace is the full complement (full) or the other eigenvectors "
                     "(history)",
                     kComplements.type, kComplements.values)
          .Add(&O::truncation, "truncation", "asebo-truncation",
               "ASEBO: covariance truncation budget (share of the trace)", NumberRange::RightOpen(0, 1))
          .Add(&O::fixed_norm, "fixed_norm", "asebo-fixed-norm",
               "ASEBO: rescale every direction to norm sqrt(n)");
  return d;
}

bool AseboSamplerOptions::IsValid(int n, Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (n < 2) return fail(Refusal{"n", "dim", Str(n), "must be >= 2 (the dimension)"});
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  return true;
}

AseboSampler::AseboSampler(int n, const AseboSamplerOptions& options)
    : n_(n),
      options_(internal::Validated("AseboSamplerOptions", options, n)),
      cov_(n, 1.0 - 1.0 / options.subspace_dim, options.truncation, options.min_components),
      a_(options.isotropic_weight0) {}

int AseboSampler::NumDirections(int requested) const {
  return mode_ == AseboMode::kWarmup || r_ == 0 ? requested : r_;
}

double AseboSampler::alpha() const { return mode_ == AseboMode::kSubspace ? 1.0 - a_ : 0.0; }

void AseboSampler::set_isotropic_weight(double a) {
  a_ = a;
  if (mode_ != AseboMode::kWarmup) ChooseMode();
}

void AseboSampler::ChooseMode() {
  if (!pca_ok_ || r_ == 0) {
    mode_ = AseboMode::kIsotropic;
    return;
  }
  // Cov = a I + b U U^T is positive definite iff a > 0 and a + b > 0 (the reference's Cholesky test).
  const double b = n_ * (1.0 - a_) / r_;
  mode_ = std::isfinite(a_) && a_ > 0.0 && a_ + b > 0.0 ? AseboMode::kSubspace : AseboMode::kIsotropic;
}

void AseboSampler::Refresh() {
  pca_ok_ = cov_.healthy() && cov_.rank() > 0 && cov_.eigenvalues().allFinite();
  r_ = 0;
  if (pca_ok_) {
    const int r =
        std::max(cov_.ComponentsFor(options_.threshold), std::min(options_.min_components, cov_.rank()));
    r_ = std::min(r, cov_.rank());
  }
  ChooseMode();
}

void AseboSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  CheckSampleRequest(request, n_);
  SampleRequest req = request;
  if (options_.fixed_norm) req.normalization = Normalization::kExactNorm;
  const TableSlices slices(req, n_);
  if (mode_ != AseboMode::kSubspace) {
    AppendFullSpaceDirections(req, slices, n_, out);
    return;
  }
  const int m = req.count;
  const int r = r_;
  const double a = a_;
  const double b = n_ * (1.0 - a) / r;
  const bool independent = a <= 1.0;  // else the U-part comes from projecting e (b < 0)
  const NoiseTable& table = *req.table;
  const double sa = std::sqrt(a);
  // The buffer only grows: r changes by a little every iteration and reallocating would cost page faults.
  if (out->buffer.rows() != n_ || out->buffer.cols() < m) out->buffer.resize(n_, m);
  auto buffer = out->buffer.leftCols(m);
  if (independent) z_.resize(r, m);
  for (int i = 0; i < m; ++i) {
    const std::uint64_t index = req.first_index + static_cast<std::uint64_t>(i);
    const Eigen::Map<const Eigen::VectorXd> e(slices(index), n_);
    if (independent) {
      // z is a table slice too (r^2 normals per iteration would cost more than the rest of the draw).
      buffer.col(i) = sa * e;
      Rng rng(req.seed, req.domain, req.stream, index);
      const auto z_offset =
          static_cast<std::int64_t>(rng.Below(static_cast<std::uint64_t>(table.size() - r + 1)));
      z_.col(i) = Eigen::Map<const Eigen::VectorXd>(table.data(z_offset), r);
    } else {
      buffer.col(i) = e;
    }
  }
  if (independent) {
    // sqrt(a) e + sqrt(b) U z.
    z_ *= std::sqrt(b);
    cov_.AddTopCombination(r, z_, buffer);
  } else {
    // sqrt(a) e + (sqrt(a + b) - sqrt(a)) U U^T e: variance a off span(U), a + b along it.
    cov_.TopCoordinates(r, buffer, &coords_);
    buffer *= sa;
    coords_ *= std::sqrt(a + b) - sa;
    cov_.AddTopCombination(r, coords_, buffer);
  }
  internal::AppendBufferColumns(m, n_, req.normalization, out);
}

void AseboSampler::ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const {
  if (mode_ != AseboMode::kSubspace) return;
  // Cov = a I + b U U^T, so Cov^-1 = (1/a) I + (1/(a + b) - 1/a) U U^T (a > 0 and a + b > 0 here).
  const double a = a_;
  const double b = n_ * (1.0 - a) / r_;
  Eigen::MatrixXd coords;
  cov_.TopCoordinates(r_, v, &coords);
  v /= a;
  coords *= 1.0 / (a + b) - 1.0 / a;
  cov_.AddTopCombination(r_, coords, v);
}

void AseboSampler::Observe(const SamplerFeedback& feedback) {
  const Eigen::VectorXd& g = *feedback.estimate;
  if (mode_ != AseboMode::kWarmup && r_ > 0) {
    // The reference updates a with this iteration's U also when it fell back to isotropic sampling.
    // The norms of an estimate of norm beyond ~1e+-154 overflow or underflow (a was then NaN): one whose
    // largest entry leaves the covariance's range has its ratio taken of g times a power of two instead,
    // which is exact, so that a is the same bit for bit.
    const int e = LargestEntryExponent(g);
    Eigen::VectorXd scaled;
    if (e != kZeroVectorExponent && std::abs(e) > DecayedCovariance::kExponentRange) {
      scaled = g.unaryExpr([e](double x) { return std::ldexp(x, -e); });
    }
    const Eigen::VectorXd& x = scaled.size() > 0 ? scaled : g;
    double in, out;
    Eigen::MatrixXd coords;
    if (options_.complement == AseboComplement::kFullSpace) {
      cov_.TopCoordinates(r_, x, &coords);
      Eigen::VectorXd outside = x;
      cov_.AddTopCombination(r_, -coords, outside);
      in = coords.norm();
      out = outside.norm();
    } else {
      // Coordinates along all kept eigenvectors, ascending: the last r are U's.
      const int m = cov_.rank();
      cov_.TopCoordinates(m, x, &coords);
      in = coords.bottomRows(r_).norm();
      out = coords.topRows(m - r_).norm();
    }
    a_ = options_.ratio == AseboRatio::kInOverOut ? in / out : out / in;
  }
  if (mode_ == AseboMode::kIsotropic) ++fallbacks_;
  cov_.Push(g);
  ++observed_;
  if (observed_ >= options_.warmup) Refresh();
}

void AseboSampler::SaveState(nlohmann::json* state) const {
  nlohmann::json cov;
  cov_.SaveState(&cov);
  // a may be infinite or NaN (the ratio's raw value); JSON has neither, so it is stored as text.
  *state = {{"a", Str(a_)}, {"observed", observed_}, {"fallbacks", fallbacks_}, {"covariance", cov}};
}

void AseboSampler::LoadState(const nlohmann::json& state) {
  DirectionSampler::LoadState(state);
  const std::string text = state.at("a").get<std::string>();
  double a = 0.0;
  if (std::from_chars(text.data(), text.data() + text.size(), a).ec != std::errc()) {
    throw std::invalid_argument("AseboSampler: saved a '" + text + "' is not a number");
  }
  const auto observed = JsonCounter(state.at("observed"));
  const auto fallbacks = JsonCounter(state.at("fallbacks"));
  if (observed < 0) {
    throw std::invalid_argument("AseboSampler: saved observed = " + Str(observed) + " must be >= 0");
  }
  // Every fallback is an observed iteration.
  if (fallbacks < 0 || fallbacks > observed) {
    throw std::invalid_argument("AseboSampler: saved fallbacks = " + Str(fallbacks) +
                                " must be in [0, observed = " + Str(observed) + "]");
  }
  DecayedCovariance cov = cov_;  // loaded into a copy: a state that does not fit changes nothing
  cov.LoadState(state.at("covariance"));
  // Every observed estimate is pushed once; a push whose eigen-update fails is not counted.
  if (cov.pushes() > observed) {
    throw std::invalid_argument("AseboSampler: saved covariance pushes = " + Str(cov.pushes()) +
                                " must be <= observed = " + Str(observed));
  }
  cov_ = std::move(cov);
  a_ = a;
  observed_ = observed;
  fallbacks_ = fallbacks;
  if (observed_ >= options_.warmup) {
    Refresh();
  } else {
    mode_ = AseboMode::kWarmup;
    r_ = 0;
    pca_ok_ = true;
  }
}

}  // namespace sges
