// Guided ES: Gaussian directions with covariance (a/n) I + ((1-a)/k) U U^T around a guiding subspace.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sges/core/options_description.h"
#include "sges/es/direction_sampler.h"
#include "sges/es/gradient_archive.h"

namespace sges {

/// Returns the surrogate gradients (n x j, one per column; no columns: use the archive) for an iteration.
using SurrogateSource = std::function<Eigen::MatrixXd(std::int64_t iteration)>;

/// Options of the Guided ES sampler; the defaults are the paper's black-box setting.
struct GuidedOptions {
  int subspace_dim = 20;  ///< k: number of past estimates spanning the guiding subspace (self-guided mode).
  int warmup = 20;        ///< Tw >= k: iterations of plain Vanilla ES while the archive fills.
  double isotropic_weight = 0.5;  ///< a in [0, 1]: weight of the isotropic part (1 - a goes to the subspace).
  /// Optional: called at every Ask with the iteration; surrogates it returns replace the archive.
  SurrogateSource surrogates;

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<GuidedOptions>& Description();
  /// Returns true if usable for dimension n; otherwise writes the offending field and value to why.
  bool IsValid(int n, Refusal* why = nullptr) const;
};

/// Draws eps = sqrt(a) e + sqrt(n (1 - a) / r) U z, e ~ N(0, I_n), z ~ N(0, I_r) (noise-table slices).
///
/// Maheswaranathan, Metz, Tucker, Choi & Sohl-Dickstein, "Guided evolutionary strategies: augmenting
/// random search with surrogate gradients", ICML 2019. Their search distribution is
/// N(0, (a/n) I_n + ((1-a)/k) U U^T), whose trace is 1; this sampler multiplies it by n, so that
/// Cov(eps) = a I_n + (n (1 - a) / r) U U^T and E|eps|^2 = a n + (1 - a) n = n, the library's convention.
/// U (n x r, orthonormal) spans either the surrogate gradients given by SetSurrogates or the options'
/// callback, or else (self-guided, as the SGES paper ran it) the last k estimates; r is the rank of
/// those vectors (k when they are independent). U is never formed: U z = G (C z) with U = G C.
class GuidedSampler final : public DirectionSampler {
 public:
  /// Creates the sampler for dimension n; throws std::invalid_argument on invalid options.
  GuidedSampler(int n, const GuidedOptions& options);

  std::string name() const override { return "ges"; }
  void Sample(const SampleRequest& request, DirectionSet* out) override;
  void ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const override;
  void Observe(const SamplerFeedback& feedback) override;
  /// Returns 1 - a, the subspace's share of E|eps|^2, once the subspace is in use; 0 before.
  double alpha() const override;
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;

  /// Uses the columns of g (n x j) as surrogate gradients from now on; zero columns are ignored.
  void SetSurrogates(const Eigen::Ref<const Eigen::MatrixXd>& g);
  /// Forgets the surrogates: the archive of past estimates guides again (after its warm-up).
  void ClearSurrogates();
  /// Returns true if surrogate gradients are in use.
  bool has_surrogates() const { return surrogates_ != nullptr; }
  /// Returns true once a guiding subspace is in use (surrogates given, or the warm-up is over).
  bool subspace_active() const;
  /// Returns the dimension r of the guiding subspace in use (0 if none).
  int subspace_rank() const;
  /// Forms the orthonormal basis U (n x r) of the guiding subspace in use; for tests and diagnostics.
  Eigen::MatrixXd Basis() const;
  /// Returns the archive of past estimates.
  const GradientArchive& archive() const { return archive_; }
  /// Returns the options.
  const GuidedOptions& options() const { return options_; }

 private:
  const GradientArchive& guide() const { return surrogates_ ? *surrogates_ : archive_; }

  int n_;
  GuidedOptions options_;
  GradientArchive archive_;
  std::unique_ptr<GradientArchive> surrogates_;  // basis of the surrogate gradients, if any
  std::int64_t observed_ = 0;                    // iterations observed so far
  // Scratch of Sample, kept to avoid allocations.
  Eigen::MatrixXd w_;
  std::vector<double> wrapped_;  // the noise of a slice that wraps around the table's end
};

}  // namespace sges
