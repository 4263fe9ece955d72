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
