#include "sges/rl/paper_options.h"

namespace sges::rl {

SgesOptions PaperSgesOptions(const RlPreset& preset, std::uint64_t seed) {
  SgesOptions o;
  o.es.seed = seed;
  o.es.num_directions = preset.num_directions;
  o.es.num_elite = preset.num_elite;
  o.es.sigma = preset.sigma;
  o.es.normalize_by_std = true;
  o.es.normalization = Normalization::kExactNorm;
  o.sampler.subspace_dim = preset.subspace_dim;
  o.sampler.warmup = preset.warmup;
  o.sampler.exploration = Exploration::kFullSpace;
  o.sampler.alpha = AlphaRuleOptions{/*alpha0=*/0.5, /*delta=*/1.05, /*alpha_max=*/0.8, /*alpha_min=*/0.1,
                                     /*adaptive=*/true};
  o.step.kind = StepKind::kMomentum;
  o.step.learning_rate = preset.learning_rate;
  o.step.momentum = 0.9;
  return o;
}

VanillaEsOptions PaperVanillaEsOptions(const RlPreset& preset, std::uint64_t seed) {
  const SgesOptions sges = PaperSgesOptions(preset, seed);
  return VanillaEsOptions{sges.es, sges.step};
}

TrainerOptions PaperTrainerOptions(const RlPreset& preset, std::uint64_t seed) {
  TrainerOptions t;
  t.seed = seed;
  t.max_timesteps = preset.timesteps;
  t.max_iterations = preset.iterations;
  return t;
}

}  // namespace sges::rl
