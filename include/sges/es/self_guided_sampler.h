// SGES: hybrid sampling between the subspace of the last k estimates and its complement (or the full space).
#pragma once

#include <string>

#include "sges/es/alpha_rule.h"
#include "sges/es/direction_sampler.h"
#include "sges/es/gradient_archive.h"

namespace sges {

/// What non-subspace directions are drawn from.
enum class Exploration {
  kFullSpace,   ///< N(0, I_n), as the authors' code does (the paper allows it).
  kComplement,  ///< N(0, I - U U^T), scaled to E|eps|^2 = n, as the paper's Eq. 2 states.
};

/// Returns "full" or "complement"; "invalid Exploration (n)" for n outside them.
std::string ToString(Exploration exploration);
/// Parses "full" or "complement"; throws std::invalid_argument naming the value otherwise.
Exploration ExplorationFromString(const std::string& text);

/// How a direction uses the subspace.
enum class Mixing {
  kChoose,  ///< Each direction comes from the subspace with probability alpha, else the other space (paper).
  kBlend,   ///< Each direction is alpha u/|u| + (1 - alpha) v/|v| (u from the subspace, v from N(0, I_n)),
            ///< rescaled to norm sqrt(n); alpha follows the iteration's best value (the authors' Swimmer).
};

/// Returns "choose" or "blend"; "invalid Mixing (n)" for n outside them.
std::string ToString(Mixing mixing);
/// Parses "choose" or "blend"; throws std::invalid_argument naming the value otherwise.
Mixing MixingFromString(const std::string& text);

/// Options of the self-guided sampler; the defaults are the paper's black-box setting.
struct SelfGuidedOptions {
  int subspace_dim = 20;  ///< k: number of past estimates spanning the subspace.
  int warmup = 20;        ///< Tw >= k: iterations of plain Vanilla ES before the subspace is used.
  Exploration exploration = Exploration::kFullSpace;  ///< What non-subspace draws come from.
  AlphaRuleOptions alpha;                             ///< The adaptive alpha of Eq. 3.
  Mixing mixing = Mixing::kChoose;                    ///< How a direction uses the subspace.
  /// Draw with the archive and alpha of one iteration earlier (the authors' RL workers receive them an
  /// iteration late): iteration t uses the estimates up to t - 2, and iteration Tw + 1 draws no subspace
  /// direction and leaves alpha unchanged.
  bool feedback_lag = false;

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<SelfGuidedOptions>& Description();
  /// Returns true if usable for dimension n; otherwise writes the offending field and value to why.
  bool IsValid(int n, Refusal* why = nullptr) const;
};

/// Draws each direction from span(U) with probability alpha, otherwise from the complement or full space.
///
/// Liu, Li & Qian, "Self-Guided Evolution Strategies with Historical Estimated Gradients", IJCAI-20.
/// Subspace draws are sqrt(n/r) U z with z ~ N(0, I_r) (r = rank of the archive, k when it is full
/// rank), so every kind of direction has E|eps|^2 = n; with kExactNorm each is rescaled to norm sqrt(n).
/// Mixing::kBlend instead blends a subspace and a full-space direction into each one (see Mixing): alpha
/// then rises when the iteration's best min(f+, f-) is below the previous iteration's and falls otherwise,
/// and while alpha < 0.01 the directions are plain full-space ones.
class SelfGuidedSampler final : public DirectionSampler {
 public:
  /// Creates the sampler for dimension n; throws std::invalid_argument on invalid options.
  SelfGuidedSampler(int n, const SelfGuidedOptions& options);

  std::string name() const override { return "sges"; }
  void Sample(const SampleRequest& request, DirectionSet* out) override;
  void ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const override;
  void Observe(const SamplerFeedback& feedback) override;
  double alpha() const override { return alpha_; }
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;

  /// Returns true once the warm-up is over and the latest archive spans a subspace.
  bool subspace_active() const;
  /// Returns true if the next Sample draws from the subspace (with feedback_lag, an iteration later than
  /// subspace_active()).
  bool drawing_from_subspace() const;
  /// Returns the archive of past estimates.
  const GradientArchive& archive() const { return archive_; }
  /// Returns the options.
  const SelfGuidedOptions& options() const { return options_; }

 private:
  int n_;
  SelfGuidedOptions options_;
  GradientArchive archive_;
  double alpha_;
  std::int64_t observed_ = 0;  // iterations observed so far
  // With feedback_lag, the archive, alpha and count one Observe behind the latest: what Sample draws from.
  GradientArchive lagged_archive_;
  double lagged_alpha_;
  std::int64_t lagged_observed_ = 0;
  double previous_best_;  // Mixing::kBlend: the best min(f+, f-) of the last iteration (NaN before one)
  // What Sample draws from: the latest state, or the lagged one.
  const GradientArchive& drawing_archive() const;
  double drawing_alpha() const;
  // Sample for Mixing::kBlend, once the subspace is in use.
  void SampleBlend(const SampleRequest& request, const TableSlices& slices, DirectionSet* out);
  // Scratch of Sample, kept to avoid allocations.
  Eigen::MatrixXd z_;
  Eigen::MatrixXd w_;
  std::vector<const double*> sub_src_;  // table slices the subspace draws take z from
};

}  // namespace sges
