// The gradient-estimating ES skeleton shared by Vanilla ES, Guided ES, SGES and ASEBO.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sges/core/bounds_options.h"
#include "sges/core/box.h"
#include "sges/core/noise_table.h"
#include "sges/core/options_description.h"
#include "sges/es/direction_sampler.h"
#include "sges/es/fitness_shaping.h"
#include "sges/es/step_rule.h"
#include "sges/strategy.h"

namespace sges {

/// Options of the antithetic estimator; the defaults are the paper's black-box setting at n = 1000.
struct GradientEsOptions {
  std::uint64_t seed = 0;                   ///< Run seed; every direction is a function of it.
  int num_directions = 50;                  ///< P: antithetic pairs per iteration (2P evaluations).
  double sigma = 0.01 / std::sqrt(1000.0);  ///< sigma: perturbation scale, x +/- sigma eps.
  int num_elite = 0;                        ///< b: keep the b best directions by min(f+, f-); 0 keeps all.
  bool normalize_by_std = false;            ///< Divide by the std of the kept values (ARS, the RL code).
  bool inverse_covariance = false;          ///< Weight directions by Sigma^-1 (the paper's Eq. 5).
  Normalization normalization = Normalization::kGaussian;  ///< How directions are scaled.
  std::int64_t noise_table_size = 0;  ///< Entries of the shared noise table; 0: NoiseTable::SizeFor(n).
  FitnessShaping fitness_shaping = FitnessShaping::kNone;  ///< What the estimate reads of the values.
  BoundsOptions bounds;  ///< Box bounds: candidates clipped into them, the iterate projected; none by default.

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<GradientEsOptions>& Description();
  /// Returns true if usable for dimension n; otherwise writes the offending field and value to why.
  bool IsValid(int n, Refusal* why = nullptr) const;
  /// Returns the noise table size for dimension n: noise_table_size, or NoiseTable::SizeFor(n) if it is 0.
  std::int64_t ResolvedNoiseTableSize(int n) const;
};

/// The antithetic ES loop: Ask draws P directions from the sampler and asks for x +/- sigma eps; Tell
/// estimates g = 1/(2 sigma m) sum (f+ - f-) eps over the m kept pairs, lets the sampler learn, and
/// applies the step rule. Only the DirectionSampler differs between the ES-family algorithms.
///
/// With bounds (GradientEsOptions::bounds) every candidate is evaluated at its projection onto the box, each
/// of the pair x +/- sigma eps clipped on its own, the estimate is made from those values as above, and the
/// iterate is projected onto the box after each step (projected gradient descent); x0 is projected too.
///
/// What the sampler gives is checked before it is used, and refused with std::invalid_argument naming the
/// field and value, the strategy left as it was (a batch still waiting for its values included): at Ask
/// (and AskProbe) its number of directions and its DirectionSet (DirectionSet::IsValid); at Tell (and
/// ProbeEstimate), a non-finite entry of a direction whose pair is left out or that made the estimate
/// non-finite.
class GradientEs final : public Strategy {
 public:
  /// Builds the strategy; table may be null (a shared table is then taken for options.seed).
  GradientEs(Eigen::VectorXd x0, const GradientEsOptions& options, std::unique_ptr<DirectionSampler> sampler,
             const StepOptions& step, std::shared_ptr<const NoiseTable> table = nullptr);

  std::string name() const override { return sampler_->name(); }
  int dimension() const override { return static_cast<int>(x_.size()); }
  const CandidateBatch& Ask() override;
  void Tell(std::span<const double> values) override;
  const Eigen::VectorXd& current() const override { return x_; }
  std::int64_t iteration() const override { return iteration_; }
  StrategyInfo info() const override;
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;
  bool has_estimator() const override { return true; }
  const CandidateBatch& AskProbe(int repeat) override;
  Eigen::VectorXd ProbeEstimate(std::span<const double> values) override;

  /// Replaces the iterate (for callers that project or reset it), projected onto the bounds; size must match.
  void set_current(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// Returns the options.
  const GradientEsOptions& options() const { return options_; }
  /// Returns the sampler.
  const DirectionSampler& sampler() const { return *sampler_; }
  /// Returns the directions of the last Ask.
  const DirectionSet& directions() const { return dirs_; }
  /// Returns the noise table in use.
  const NoiseTable& noise_table() const { return *table_; }
  /// Returns the box of the bounds (unbounded without them), with the projection.
  const Box& box() const { return box_; }

 private:
  // Returns the sampler's number of directions for this iteration; throws std::invalid_argument unless it is
  // from 1 to the number of distinct directions the table gives.
  int DirectionCount() const;
  // Draws count directions into dirs and their candidates into batch. If the sampler throws or writes a set
  // that DirectionSet::IsValid refuses (std::invalid_argument), dirs and batch are left as they were if keep
  // (a batch still waits for its values), and emptied otherwise.
  void Build(RngDomain domain, std::uint64_t first_index, int count, bool keep, DirectionSet* dirs,
             CandidateBatch* batch);
  // Throws std::invalid_argument if the direction of a pair whose values are not finite has non-finite
  // entries: the pair would be left out of the estimate without a word.
  void CheckSkippedDirections(const DirectionSet& dirs, std::span<const double> values) const;
  // Throws std::invalid_argument naming the entry if direction i of dirs has a non-finite one.
  void CheckEntriesFinite(const DirectionSet& dirs, int i) const;
  // Called when Estimate gave a non-finite g from finite weights: throws std::invalid_argument if a kept
  // direction has non-finite entries; returns if none has (the sum overflowed, or Sigma^-1 did).
  void ExplainNonFiniteEstimate(const DirectionSet& dirs) const;
  // Writes the estimate of dirs/values into g and min(f+, f-) per direction into best; returns false,
  // leaving g as it was, if a direction's weight is not finite (finite values whose difference overflows).
  bool Estimate(const DirectionSet& dirs, std::span<const double> values, Eigen::VectorXd* g,
                std::vector<double>* best);
  // LoadState without the restore on failure.
  void LoadStateUnchecked(const nlohmann::json& state);

  Eigen::VectorXd x_;
  GradientEsOptions options_;
  Box box_;  // unbounded without bounds
  std::unique_ptr<DirectionSampler> sampler_;
  StepRule step_;
  std::shared_ptr<const NoiseTable> table_;
  std::int64_t iteration_ = 0;
  std::int64_t distinct_directions_ = 0;  // DistinctSlices of the table for n
  DirectionSet dirs_;
  DirectionSet drawn_;  // drawn while the last batch waits for its values; swapped into dirs_ once checked
  CandidateBatch batch_;
  DirectionSet probe_dirs_;
  CandidateBatch probe_batch_;
  Eigen::VectorXd estimate_;
  Eigen::VectorXd next_estimate_;  // Tell's estimate, swapped into estimate_ once it is known to be finite
  std::vector<double> weights_;    // Estimate's weight per kept direction
  std::vector<double> kept_values_, ranks_, shaped_;  // centered ranks: the kept pairs' values, ranks
  std::vector<double> best_;
  std::vector<int> order_;
  Eigen::VectorXd scratch_;
  double subspace_fraction_ = 0.0;
  int num_directions_ = 0;  // directions of the last Ask that succeeded
  bool asked_ = false;
};

}  // namespace sges
