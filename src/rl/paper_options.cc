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
  // Every RL result in docs/ reads its directions from this table; its 128 MiB and tenth of a second are
  // nothing beside a training run.
  o.es.noise_table_size = NoiseTable::kLargeSize;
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

RlPreset AuthorsCodePreset(const std::string& env) {
  const RlPreset& own = PresetFor(env);
  if (env != "Ant-v2") return own;
  // HalfCheetah-v2's eta, sigma, P, b, k and Tw, with Ant-v2's name and budget.
  RlPreset preset = PresetFor("HalfCheetah-v2");
  preset.env = own.env;
  preset.iterations = own.iterations;
  preset.timesteps = own.timesteps;
  preset.from_paper = own.from_paper;
  return preset;
}

SgesOptions AuthorsCodeSgesOptions(const std::string& env, std::uint64_t seed) {
  SgesOptions o = PaperSgesOptions(AuthorsCodePreset(env), seed);
  o.sampler.feedback_lag = true;
  o.sampler.alpha.empty_group = EmptyGroup::kSkip;
  if (env == "Humanoid-v2") o.es.normalization = Normalization::kGaussian;
  if (env == "Swimmer-v2") o.sampler.mixing = Mixing::kBlend;
  return o;
}

TrainerOptions AuthorsCodeTrainerOptions(const std::string& env, std::uint64_t seed) {
  TrainerOptions t = PaperTrainerOptions(AuthorsCodePreset(env), seed);
  t.pair_resets = PairResets::kIndependent;
  return t;
}

VanillaEsOptions ArsOptions(const RlPreset& preset, std::uint64_t seed) {
  VanillaEsOptions o = PaperVanillaEsOptions(preset, seed);
  o.es.normalization = Normalization::kGaussian;
  o.step.kind = StepKind::kSgd;
  return o;
}

}  // namespace sges::rl
