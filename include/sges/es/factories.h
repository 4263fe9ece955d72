// One-line constructors for the ES-family strategies: the skeleton plus the sampler that defines each.
#pragma once

#include <memory>

#include "sges/es/asebo_sampler.h"
#include "sges/es/gradient_es.h"
#include "sges/es/guided_sampler.h"
#include "sges/es/self_guided_sampler.h"

namespace sges {

/// Options of Vanilla ES.
struct VanillaEsOptions {
  GradientEsOptions es;  ///< Estimator options (seed, P, sigma, ...).
  StepOptions step;      ///< Step rule.

  /// Returns the description of the fields of all parts, under the keys of their own descriptions.
  static const OptionsDescription<VanillaEsOptions>& Description();
};

/// Options of SGES.
struct SgesOptions {
  GradientEsOptions es;       ///< Estimator options (seed, P, sigma, ...).
  SelfGuidedOptions sampler;  ///< Subspace size, warm-up, exploration, alpha rule.
  StepOptions step;           ///< Step rule.

  /// Returns the description of the fields of all parts, under the keys of their own descriptions.
  static const OptionsDescription<SgesOptions>& Description();
};

/// Options of Guided ES.
struct GuidedEsOptions {
  GradientEsOptions es;   ///< Estimator options (seed, P, sigma, ...).
  GuidedOptions sampler;  ///< Subspace size, warm-up, a, surrogate source.
  StepOptions step;       ///< Step rule.

  /// Returns the description of the fields of all parts, under the keys of their own descriptions.
  static const OptionsDescription<GuidedEsOptions>& Description();
};

/// Options of ASEBO.
struct AseboOptions {
  GradientEsOptions es;         ///< Estimator options (seed, P during the warm-up, sigma, ...).
  AseboSamplerOptions sampler;  ///< Memory k, warm-up, explained-variance threshold, ratio rule, ...
  StepOptions step;             ///< Step rule.

  /// Returns the description of the fields of all parts, under the keys of their own descriptions.
  static const OptionsDescription<AseboOptions>& Description();
};

/// Builds Vanilla ES (GradientEs + IsotropicSampler) at x0; throws std::invalid_argument on bad options.
std::unique_ptr<GradientEs> MakeVanillaEs(Eigen::VectorXd x0, const VanillaEsOptions& options,
                                          std::shared_ptr<const NoiseTable> table = nullptr);

/// Builds SGES (GradientEs + SelfGuidedSampler) at x0; throws std::invalid_argument on bad options.
std::unique_ptr<GradientEs> MakeSges(Eigen::VectorXd x0, const SgesOptions& options,
                                     std::shared_ptr<const NoiseTable> table = nullptr);

/// Builds Guided ES (GradientEs + GuidedSampler) at x0; throws std::invalid_argument on bad options.
std::unique_ptr<GradientEs> MakeGuidedEs(Eigen::VectorXd x0, const GuidedEsOptions& options,
                                         std::shared_ptr<const NoiseTable> table = nullptr);

/// Builds ASEBO (GradientEs + AseboSampler) at x0; throws std::invalid_argument on bad options.
std::unique_ptr<GradientEs> MakeAsebo(Eigen::VectorXd x0, const AseboOptions& options,
                                      std::shared_ptr<const NoiseTable> table = nullptr);

}  // namespace sges
