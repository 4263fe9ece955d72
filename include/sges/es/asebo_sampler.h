// ASEBO: directions around the principal subspace of a decayed covariance of past estimates.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "sges/core/options_description.h"
#include "sges/es/decayed_covariance.h"
#include "sges/es/direction_sampler.h"

namespace sges {

/// Which norm ratio sets the isotropic weight a after each iteration.
enum class AseboRatio {
  kInOverOut,  ///< a = |U U^T g| / |(I - U U^T) g|: the SGES authors' ASEBO baseline (the paper's runs).
  kOutOverIn,  ///< a = |(I - U U^T) g| / |U U^T g|: the ASEBO paper's rule.
};

/// Returns "in-over-out" or "out-over-in"; "invalid AseboRatio (n)" for n outside them.
std::string ToString(AseboRatio ratio);
/// Parses "in-over-out" or "out-over-in"; throws std::invalid_argument naming the value otherwise.
AseboRatio AseboRatioFromString(const std::string& text);

/// What counts as the part of the gradient outside the subspace in the ratio.
enum class AseboComplement {
  kFullSpace,  ///< (I - U U^T) g: all of R^n outside span(U), as with the SGES authors' n x n eigenvectors.
  kHistory,  ///< g along the covariance's other kept eigenvectors, as the ASEBO code's PCA of past estimates.
};

/// Returns "full" or "history"; "invalid AseboComplement (n)" for n outside them.
std::string ToString(AseboComplement complement);
/// Parses "full" or "history"; throws std::invalid_argument naming the value otherwise.
AseboComplement AseboComplementFromString(const std::string& text);

/// How the last iteration's directions were drawn.
enum class AseboMode {
  kWarmup,     ///< Plain ES with the requested number of directions while the covariance fills.
  kSubspace,   ///< From (a/n) I + ((1-a)/r) U U^T with r directions.
  kIsotropic,  ///< Isotropic fallback with r directions: the covariance is not positive definite for this a,
               ///< or the PCA failed (the reference's LinAlgError path).
};

/// Options of the ASEBO sampler; the defaults are the SGES paper's ASEBO baseline.
struct AseboSamplerOptions {
  int subspace_dim = 20;           ///< k: covariance memory (decay lambda = 1 - 1/k).
  int warmup = 20;                 ///< Iterations of plain ES before the PCA is used (the authors use k).
  double threshold = 0.995;        ///< Share of the variance the kept principal components must explain.
  int min_components = 10;         ///< Lower bound on r (capped by the rank available).
  double isotropic_weight0 = 0.5;  ///< a (the isotropic weight) for the first iteration after the warm-up.
  AseboRatio ratio = AseboRatio::kInOverOut;                 ///< How a adapts.
  AseboComplement complement = AseboComplement::kFullSpace;  ///< What "out" of the subspace means for a.
  double truncation = 1e-3;  ///< Covariance truncation budget (DecayedCovariance).
  bool fixed_norm = true;    ///< Rescale every direction to norm sqrt(n), as ASEBO does.

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<AseboSamplerOptions>& Description();
  /// Returns true if usable for dimension n; otherwise writes the offending field and value to why.
  bool IsValid(int n, Refusal* why = nullptr) const;
};

/// ASEBO's sampler: r principal components of C <- lambda C + (1 - lambda) g g^T explaining `threshold`
/// of its variance (r >= min(min_components, rank)) span U, and r directions are drawn per iteration.
///
/// Choromanski, Pacchiano, Parker-Holder, Tang & Sindhwani, "From Complexity to Simplicity: Adaptive
/// ES-Active Subspaces for Blackbox Optimization", NeurIPS 2019. Directions follow
/// Cov(eps) = a I + (n (1 - a) / r) U U^T (n times the paper's (a/n) I + ((1-a)/r) U U^T) and are then
/// rescaled to norm sqrt(n) (fixed_norm). For a <= 1 a direction is sqrt(a) e + sqrt(n (1-a)/r) U z (e and
/// z both slices of the noise table at offsets drawn from the direction's stream); for
/// 1 < a < n / (n - r), where the covariance is still positive definite, it is
/// sqrt(a) e + (sqrt(a + b) - sqrt(a)) U U^T e with b = n (1 - a) / r; for larger a, a non-finite a or a
/// failed PCA the iteration samples isotropically (kIsotropic), as the reference does when its Cholesky
/// factorisation fails. The covariance is never formed as n x n (see DecayedCovariance).
class AseboSampler final : public DirectionSampler {
 public:
  /// Creates the sampler for dimension n; throws std::invalid_argument on invalid options.
  AseboSampler(int n, const AseboSamplerOptions& options);

  std::string name() const override { return "asebo"; }
  /// Returns requested during the warm-up (or after a failed PCA), the chosen rank r otherwise.
  int NumDirections(int requested) const override;
  void Sample(const SampleRequest& request, DirectionSet* out) override;
  void ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const override;
  void Observe(const SamplerFeedback& feedback) override;
  /// Returns 1 - a, the subspace's weight, in kSubspace mode; 0 otherwise.
  double alpha() const override;
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;

  /// Returns how the next directions will be drawn.
  AseboMode mode() const { return mode_; }
  /// Returns the isotropic weight a (may be out of [0, 1]: see the class comment).
  double isotropic_weight() const { return a_; }
  /// Returns the number of principal components r in use (0 during the warm-up).
  int components() const { return r_; }
  /// Forms U (n x r), the principal components in use, by descending eigenvalue; for tests and diagnostics.
  Eigen::MatrixXd basis() const { return cov_.TopEigenvectors(r_); }
  /// Returns the decayed covariance.
  const DecayedCovariance& covariance() const { return cov_; }
  /// Returns the number of iterations that fell back to isotropic sampling.
  std::int64_t fallbacks() const { return fallbacks_; }
  /// Returns the options.
  const AseboSamplerOptions& options() const { return options_; }

  /// Sets a and re-decides the mode; for tests of the sampling formula.
  void set_isotropic_weight(double a);

 private:
  void Refresh();     // recomputes r from the covariance, then the mode
  void ChooseMode();  // kSubspace or kIsotropic from a, r and whether the PCA worked

  int n_;
  AseboSamplerOptions options_;
  DecayedCovariance cov_;
  double a_;
  int r_ = 0;  // U is the covariance's top r eigenvectors, used in factored form
  bool pca_ok_ = true;
  AseboMode mode_ = AseboMode::kWarmup;
  std::int64_t observed_ = 0;
  std::int64_t fallbacks_ = 0;
  // Scratch of Sample.
  Eigen::MatrixXd z_;
  Eigen::MatrixXd coords_;
};

}  // namespace sges
