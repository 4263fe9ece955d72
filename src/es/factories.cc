#include "sges/es/factories.h"

#include "sges/es/isotropic_sampler.h"

namespace sges {
namespace {

// Returns a GradientEs from x0 whose directions come from a Sampler built on options.sampler.
template <class Sampler, class Options>
std::unique_ptr<GradientEs> MakeWithSampler(Eigen::VectorXd x0, const Options& options,
                                            std::shared_ptr<const NoiseTable> table) {
  const int n = static_cast<int>(x0.size());
  auto sampler = std::make_unique<Sampler>(n, options.sampler);
  return std::make_unique<GradientEs>(std::move(x0), options.es, std::move(sampler), options.step,
                                      std::move(table));
}

}  // namespace

const OptionsDescription<VanillaEsOptions>& VanillaEsOptions::Description() {
  static const auto d = OptionsDescription<VanillaEsOptions>("VanillaEsOptions")
                            .Nest(&VanillaEsOptions::es, "es", GradientEsOptions::Description())
                            .Nest(&VanillaEsOptions::step, "step", StepOptions::Description());
  return d;
}

const OptionsDescription<SgesOptions>& SgesOptions::Description() {
  static const auto d = OptionsDescription<SgesOptions>("SgesOptions")
                            .Nest(&SgesOptions::es, "es", GradientEsOptions::Description())
                            .Nest(&SgesOptions::step, "step", StepOptions::Description())
                            .Nest(&SgesOptions::sampler, "sampler", SelfGuidedOptions::Description());
  return d;
}

const OptionsDescription<GuidedEsOptions>& GuidedEsOptions::Description() {
  static const auto d = OptionsDescription<GuidedEsOptions>("GuidedEsOptions")
                            .Nest(&GuidedEsOptions::es, "es", GradientEsOptions::Description())
                            .Nest(&GuidedEsOptions::step, "step", StepOptions::Description())
                            .Nest(&GuidedEsOptions::sampler, "sampler", GuidedOptions::Description());
  return d;
}

const OptionsDescription<AseboOptions>& AseboOptions::Description() {
  static const auto d = OptionsDescription<AseboOptions>("AseboOptions")
                            .Nest(&AseboOptions::es, "es", GradientEsOptions::Description())
                            .Nest(&AseboOptions::step, "step", StepOptions::Description())
                            .Nest(&AseboOptions::sampler, "sampler", AseboSamplerOptions::Description());
  return d;
}

std::unique_ptr<GradientEs> MakeVanillaEs(Eigen::VectorXd x0, const VanillaEsOptions& options,
                                          std::shared_ptr<const NoiseTable> table) {
  const int n = static_cast<int>(x0.size());
  return std::make_unique<GradientEs>(std::move(x0), options.es, std::make_unique<IsotropicSampler>(n),
                                      options.step, std::move(table));
}

std::unique_ptr<GradientEs> MakeSges(Eigen::VectorXd x0, const SgesOptions& options,
                                     std::shared_ptr<const NoiseTable> table) {
  return MakeWithSampler<SelfGuidedSampler>(std::move(x0), options, std::move(table));
}

std::unique_ptr<GradientEs> MakeGuidedEs(Eigen::VectorXd x0, const GuidedEsOptions& options,
                                         std::shared_ptr<const NoiseTable> table) {
  return MakeWithSampler<GuidedSampler>(std::move(x0), options, std::move(table));
}

std::unique_ptr<GradientEs> MakeAsebo(Eigen::VectorXd x0, const AseboOptions& options,
                                      std::shared_ptr<const NoiseTable> table) {
  return MakeWithSampler<AseboSampler>(std::move(x0), options, std::move(table));
}

}  // namespace sges
