#include "sges/es/gradient_es.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "core/validation.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/core/load_or_keep.h"
#include "sges/core/saved_state.h"

namespace sges {
namespace {

// Returns the index of the first non-finite entry of v[0, n), or -1 if every entry is finite.
int FirstNonFinite(const double* v, int n) {
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(v[j])) return j;
  }
  return -1;
}

}  // namespace

const OptionsDescription<GradientEsOptions>& GradientEsOptions::Description() {
  using O = GradientEsOptions;
  static const auto d =
      OptionsDescription<O>("GradientEsOptions")
          .Add(&O::seed, "seed", "seed", "Run seed: every direction is a function of it")
          .Add(&O::num_directions, "num_directions", "pop", "P: antithetic direction pairs per iteration",
               NumberRange::AtLeast(1))
          .Add(&O::sigma, "sigma", "sigma", "Perturbation scale sigma", NumberRange::Above(0))
          .Add(&O::num_elite, "num_elite", "elite", "Keep the b best directions by min(f+, f-) (0 keeps all)",
               NumberRange::AtLeast(0))
          .Add(&O::normalize_by_std, "normalize_by_std", "std-normalize",
               "Divide the estimate by the std of the kept values")
          .Add(&O::inverse_covariance, "inverse_covariance", "inverse-cov",
               "Use the Sigma^-1 estimator of the paper's Eq. 5")
          .AddChoice(&O::normalization, "normalization", "normalization",
                     "Direction scaling: gaussian or exact-norm", "Normalization",
                     {{Normalization::kGaussian, "gaussian"}, {Normalization::kExactNorm, "exact-norm"}})
          .Add(&O::noise_table_size, "noise_table_size", "noise-table", "Entries of the shared noise table",
               NumberRange::AtLeast(1).Or(0, "1024 n as a power of two in [2^20, 2^24]"))
          .AddChoice(&O::fitness_shaping, "fitness_shaping", "fitness-shaping",
                     "What the estimate reads: the values (none) or their centered ranks in [-0.5, 0.5] "
                     "(centered-ranks, OpenAI-ES)",
                     "FitnessShaping", FitnessShapingNames())
          .Nest(&O::bounds, "bounds", BoundsOptions::Description());
  return d;
}

bool GradientEsOptions::IsValid(int n, Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (num_elite > num_directions) {
    return fail("num_elite", Str(num_elite), "must be in [0, num_directions = " + Str(num_directions) + "]");
  }
  if (noise_table_size != 0 && noise_table_size < n) {
    return fail("noise_table_size", Str(noise_table_size), "must be >= the dimension n = " + Str(n));
  }
  if (Refusal r; !bounds.IsValid(n, &r)) {
    r.field = "bounds." + r.field;
    return fail(std::move(r));
  }
  return true;
}

std::int64_t GradientEsOptions::ResolvedNoiseTableSize(int n) const {
  return noise_table_size != 0 ? noise_table_size : NoiseTable::SizeFor(n);
}

GradientEs::GradientEs(Eigen::VectorXd x0, const GradientEsOptions& options,
                       std::unique_ptr<DirectionSampler> sampler, const StepOptions& step,
                       std::shared_ptr<const NoiseTable> table)
    : x_(std::move(x0)),
      options_(options),
      sampler_(std::move(sampler)),
      step_(static_cast<int>(x_.size()), step),
      table_(std::move(table)) {
  const int n = static_cast<int>(x_.size());
  if (n < 1) throw std::invalid_argument("GradientEs: x0 is empty");
  if (!x_.allFinite()) throw std::invalid_argument("GradientEs: x0 has non-finite entries");
  if (!sampler_) throw std::invalid_argument("GradientEs: sampler is null");
  internal::Validated("GradientEsOptions", options, n);
  box_ = Box(options.bounds, n, BoxRepair::kProjection);
  box_.Repair(x_);
  if (!table_) table_ = NoiseTable::Shared(options.seed, options.ResolvedNoiseTableSize(n));
  if (table_->size() < n) {
    throw std::invalid_argument("GradientEs: noise table has " + Str(table_->size()) +
                                " entries, fewer than n = " + Str(n));
  }
  const int per_iteration = sampler_->NumDirections(options.num_directions);
  if (per_iteration < 1) {
    throw std::invalid_argument("DirectionSampler: NumDirections(" + Str(options.num_directions) +
                                ") = " + Str(per_iteration) + " must be >= 1, from sampler '" + name() + "'");
  }
  distinct_directions_ = DistinctSlices(table_->size(), n);
  if (distinct_directions_ < per_iteration) {
    throw std::invalid_argument(
        "GradientEsOptions: noise_table_size = " + Str(options.noise_table_size) + " (" +
        Str(table_->size()) + " entries in whole blocks) gives only " +
        Str(DistinctSlices(table_->size(), n)) + " distinct directions of n = " + Str(n) +
        " entries, fewer than the " + Str(per_iteration) +
        " of an iteration: the directions would repeat (num_directions x n entries always suffice)");
  }
  estimate_ = Eigen::VectorXd::Zero(n);
}

int GradientEs::DirectionCount() const {
  const int count = sampler_->NumDirections(options_.num_directions);
  if (count < 1 || count > distinct_directions_) {
    throw std::invalid_argument(
        "DirectionSampler: NumDirections(" + Str(options_.num_directions) + ") = " + Str(count) +
        (count < 1
             ? " must be >= 1"
             : " is more than the " + Str(distinct_directions_) + " distinct directions of the noise table") +
        ", from sampler '" + name() + "' at iteration " + Str(iteration_));
  }
  return count;
}

void GradientEs::Build(RngDomain domain, std::uint64_t first_index, int count, bool keep, DirectionSet* dirs,
                       CandidateBatch* batch) {
  // Drawn aside only to keep a batch that waits for its values: a second buffer that takes turns with the
  // first would leave the draw of every iteration out of cache (Guided ES at n = 1000: 400 KB each).
  DirectionSet* out = keep ? &drawn_ : dirs;
  out->Clear();
  SampleRequest request;
  request.seed = options_.seed;
  request.domain = domain;
  request.stream = static_cast<std::uint64_t>(iteration_);
  request.first_index = first_index;
  request.count = count;
  request.table = table_.get();
  request.normalization = options_.normalization;
  try {
    sampler_->Sample(request, out);
    std::string why;
    if (!out->IsValid(count, &why)) {
      throw std::invalid_argument("DirectionSet: " + why + ", from sampler '" + name() + "' at iteration " +
                                  Str(iteration_));
    }
  } catch (...) {
    if (!keep) {  // half drawn: nothing may be read from it
      dirs->Clear();
      batch->Clear();
    }
    throw;
  }
  // A swap, not a copy: the buffers only change hands (and each keeps its size, so nothing is reallocated).
  if (keep) std::swap(drawn_, *dirs);
  batch->Clear();
  batch->center = &x_;
  batch->box = box_.bounded() ? &box_ : nullptr;
  batch->iteration = static_cast<std::uint64_t>(iteration_);
  batch->directions = dirs->raw;
  for (int i = 0; i < dirs->size(); ++i) {
    const double c = options_.sigma * dirs->scale[i];
    for (double sign : {1.0, -1.0}) {
      batch->direction_of.push_back(i);
      batch->coefficient.push_back(sign * c);
      batch->pair_of.push_back(static_cast<std::uint32_t>(i));
    }
  }
}

const CandidateBatch& GradientEs::Ask() {
  Build(RngDomain::kDirection, 0, DirectionCount(), /*keep=*/asked_, &dirs_, &batch_);
  num_directions_ = dirs_.size();
  asked_ = true;
  return batch_;
}

bool GradientEs::Estimate(const DirectionSet& dirs, std::span<const double> values, Eigen::VectorXd* g,
                          std::vector<double>* best) {
  const int m = dirs.size();
  const int n = dimension();
  best->assign(static_cast<size_t>(m), std::numeric_limits<double>::quiet_NaN());
  order_.clear();
  for (int i = 0; i < m; ++i) {
    const double fp = values[2 * i], fm = values[2 * i + 1];
    if (std::isfinite(fp) && std::isfinite(fm)) {
      (*best)[i] = std::min(fp, fm);
      order_.push_back(i);
    }
  }
  if (options_.num_elite > 0 && options_.num_elite < static_cast<int>(order_.size())) {
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return (*best)[a] < (*best)[b]; });
    order_.resize(static_cast<size_t>(options_.num_elite));
    std::sort(order_.begin(), order_.end());  // sum in index order, whatever the ranking
  }
  const int kept = static_cast<int>(order_.size());
  if (kept == 0) {
    g->setZero(n);
    return true;
  }
  // With centered ranks the estimate reads, in place of each value of a kept pair, its rank among them.
  const double* v = values.data();
  if (options_.fitness_shaping == FitnessShaping::kCenteredRanks) {
    kept_values_.clear();
    for (int i : order_) {
      kept_values_.push_back(values[2 * i]);
      kept_values_.push_back(values[2 * i + 1]);
    }
    ranks_.resize(kept_values_.size());
    CenteredRanks(kept_values_, ranks_);
    shaped_.assign(values.size(), 0.0);
    for (int q = 0; q < kept; ++q) {
      const auto at = 2 * static_cast<std::size_t>(order_[static_cast<std::size_t>(q)]);
      shaped_[at] = ranks_[2 * static_cast<std::size_t>(q)];
      shaped_[at + 1] = ranks_[2 * static_cast<std::size_t>(q) + 1];
    }
    v = shaped_.data();
  }
  double divisor = 2.0 * options_.sigma * kept;
  if (options_.normalize_by_std) {
    double mean = 0.0;
    for (int i : order_) mean += v[2 * i] + v[2 * i + 1];
    mean /= 2.0 * kept;
    double var = 0.0;
    for (int i : order_) {
      var += (v[2 * i] - mean) * (v[2 * i] - mean) + (v[2 * i + 1] - mean) * (v[2 * i + 1] - mean);
    }
    const double sd = std::sqrt(var / (2.0 * kept));
    if (sd > 0.0 && std::isfinite(sd)) divisor *= sd;
  }
  weights_.clear();
  for (int i : order_) {
    weights_.push_back((v[2 * i] - v[2 * i + 1]) / divisor * dirs.scale[i]);
    if (!std::isfinite(weights_.back())) return false;  // g as it was
  }
  g->setZero(n);
  for (size_t q = 0; q < order_.size(); ++q) {
    const int i = order_[q];
    const double w = weights_[q];
    if (options_.inverse_covariance) {
      scratch_ = w * dirs.Raw(i, n);
      sampler_->ApplyInverseCovariance(dirs.origin[i], scratch_);
      *g += scratch_;
    } else {
      g->noalias() += w * dirs.Raw(i, n);
    }
  }
  return true;
}

void GradientEs::Tell(std::span<const double> values) {
  if (!asked_) throw std::logic_error("GradientEs::Tell called without a matching Ask");
  if (static_cast<int>(values.size()) != batch_.size()) {
    throw std::invalid_argument("GradientEs::Tell: got " + Str(static_cast<int>(values.size())) +
                                " values for " + Str(batch_.size()) + " candidates");
  }
  CheckSkippedDirections(dirs_, values);
  // The estimate is made aside and kept only if it is finite: a weight that overflows, or a sum of finite
  // weights that does (|w| near 1e307), leaves the whole state as it was.
  const bool finite_weights = Estimate(dirs_, values, &next_estimate_, &best_);
  const bool finite = finite_weights && next_estimate_.allFinite();
  if (finite_weights && !finite) ExplainNonFiniteEstimate(dirs_);
  if (!finite) {
    throw NonFiniteUpdate(name() + ": the gradient estimate of iteration " + Str(iteration_) +
                          " is not finite: the values are finite but differ by more than a double holds");
  }
  estimate_.swap(next_estimate_);
  int sub = 0;
  for (Origin o : dirs_.origin) sub += o == Origin::kSubspace;
  subspace_fraction_ = dirs_.size() > 0 ? static_cast<double>(sub) / dirs_.size() : 0.0;
  SamplerFeedback feedback;
  feedback.iteration = iteration_;
  feedback.directions = &dirs_;
  feedback.best_of_pair = best_;
  feedback.estimate = &estimate_;
  sampler_->Observe(feedback);
  step_.Apply(estimate_, x_);
  box_.Repair(x_);
  ++iteration_;
  asked_ = false;
}

void GradientEs::CheckSkippedDirections(const DirectionSet& dirs, std::span<const double> values) const {
  for (int i = 0; i < dirs.size(); ++i) {
    if (!std::isfinite(values[2 * i]) || !std::isfinite(values[2 * i + 1])) CheckEntriesFinite(dirs, i);
  }
}

void GradientEs::CheckEntriesFinite(const DirectionSet& dirs, int i) const {
  const int j = FirstNonFinite(dirs.raw[i], dimension());
  if (j >= 0) {
    throw std::invalid_argument("DirectionSet: raw[" + Str(i) + "][" + Str(j) + "] = " + Str(dirs.raw[i][j]) +
                                " must be finite, from sampler '" + name() + "' at iteration " +
                                Str(iteration_));
  }
}

void GradientEs::ExplainNonFiniteEstimate(const DirectionSet& dirs) const {
  for (int i : order_) CheckEntriesFinite(dirs, i);
}

const CandidateBatch& GradientEs::AskProbe(int repeat) {
  const int count = DirectionCount();
  Build(RngDomain::kVariance, static_cast<std::uint64_t>(repeat) * static_cast<std::uint64_t>(count), count,
        /*keep=*/false, &probe_dirs_, &probe_batch_);
  return probe_batch_;
}

Eigen::VectorXd GradientEs::ProbeEstimate(std::span<const double> values) {
  if (static_cast<int>(values.size()) != probe_batch_.size()) {
    throw std::invalid_argument("GradientEs::ProbeEstimate: wrong number of values");
  }
  CheckSkippedDirections(probe_dirs_, values);
  Eigen::VectorXd g;
  std::vector<double> best;
  // An overflowing probe is a non-finite estimate (so is its variance), not a missing one.
  if (!Estimate(probe_dirs_, values, &g, &best)) {
    g.setConstant(dimension(), std::numeric_limits<double>::infinity());
  } else if (!g.allFinite()) {
    ExplainNonFiniteEstimate(probe_dirs_);
  }
  return g;
}

void GradientEs::set_current(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != x_.size()) throw std::invalid_argument("GradientEs::set_current: wrong size");
  x_ = x;
  box_.Repair(x_);
}

StrategyInfo GradientEs::info() const {
  StrategyInfo info;
  info.alpha = sampler_->alpha();
  info.subspace_fraction = subspace_fraction_;
  info.sigma = options_.sigma;
  info.num_directions = num_directions_;
  info.estimate = iteration_ > 0 ? &estimate_ : nullptr;
  return info;
}

void GradientEs::SaveState(nlohmann::json* state) const {
  nlohmann::json sampler, step;
  sampler_->SaveState(&sampler);
  step_.SaveState(&step);
  *state = {{"strategy", name()},
            {"seed", options_.seed},
            {"dimension", dimension()},
            {"iteration", iteration_},
            {"x", std::vector<double>(x_.data(), x_.data() + x_.size())},
            {"estimate", std::vector<double>(estimate_.data(), estimate_.data() + estimate_.size())},
            {"subspace_fraction", subspace_fraction_},
            {"sampler", sampler},
            {"step", step}};
}

void GradientEs::LoadState(const nlohmann::json& state) {
  LoadOrKeep(
      state, "GradientEs", [this](nlohmann::json* backup) { SaveState(backup); },
      [this](const nlohmann::json& s) { LoadStateUnchecked(s); });
}

void GradientEs::LoadStateUnchecked(const nlohmann::json& state) {
  internal::RequireSavedStrategy(state, "GradientEs", name());
  internal::RequireSavedSeed(state, "GradientEs", options_.seed);
  const auto x = state.at("x").get<std::vector<double>>();
  const auto g = state.at("estimate").get<std::vector<double>>();
  if (static_cast<int>(x.size()) != dimension() || static_cast<int>(g.size()) != dimension()) {
    throw std::invalid_argument("GradientEs: state has dimension " + Str(static_cast<int>(x.size())) +
                                ", expected " + Str(dimension()));
  }
  // x and the estimate are not checked for finiteness: an overflowing run can leave either non-finite (and
  // saves it). With bounds, x is always projected onto the box.
  if (const int i = box_.FirstOutside(Eigen::Map<const Eigen::VectorXd>(x.data(), dimension())); i >= 0) {
    throw std::invalid_argument("GradientEs: saved x[" + Str(i) + "] = " + Str(x[static_cast<size_t>(i)]) +
                                " is outside the bounds [" + Str(box_.lower()[i]) + ", " +
                                Str(box_.upper()[i]) + "] (the iterate is projected onto them)");
  }
  const auto iteration = JsonCounter(state.at("iteration"));
  if (iteration < 0)
    throw std::invalid_argument("GradientEs: saved iteration = " + Str(iteration) + " must be >= 0");
  const double fraction = state.at("subspace_fraction").get<double>();
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("GradientEs: saved subspace_fraction = " + Str(fraction) +
                                " must be in [0, 1]");
  }
  sampler_->LoadState(state.at("sampler"));
  step_.LoadState(state.at("step"));
  // Tell applies exactly one step per iteration, and nothing else moves either count (the step rule is the
  // strategy's own). The sampler's count is not compared: a sampler can observe estimates before it is
  // handed to the strategy.
  if (step_.steps() != iteration) {
    throw std::invalid_argument("GradientEs: saved step count = " + Str(step_.steps()) +
                                " must equal iteration = " + Str(iteration) + " (one step per iteration)");
  }
  x_ = Eigen::Map<const Eigen::VectorXd>(x.data(), dimension());
  estimate_ = Eigen::Map<const Eigen::VectorXd>(g.data(), dimension());
  iteration_ = iteration;
  subspace_fraction_ = fraction;
  asked_ = false;
}

}  // namespace sges
