// The options of the authors' RL code (sges.py) for one task: strategy and trainer, from its preset.
#pragma once

#include <cstdint>
#include <string>

#include "sges/es/factories.h"
#include "sges/rl/presets.h"
#include "sges/rl/trainer.h"

namespace sges::rl {

/// Returns SGES's options as the authors' sges.py trains preset's task.
///
/// The preset gives P, b, sigma, eta, k and Tw; the rest is the same on every task (notes.md sections 2 and
/// 5): momentum SGD with beta 0.9, unit-norm directions (Normalization::kExactNorm), the kept values divided
/// by their std, full-space exploration, and the RL alpha rule (alpha0 0.5, delta 1.05, between 0.1 and 0.8).
/// `sges train --algo sges --preset paper` runs these options.
SgesOptions PaperSgesOptions(const RlPreset& preset, std::uint64_t seed);

/// Returns Vanilla ES's options of the same runs (ARS V2-t): PaperSgesOptions' estimator and step rule.
VanillaEsOptions PaperVanillaEsOptions(const RlPreset& preset, std::uint64_t seed);

/// Returns trainer options with the preset's budget (its timesteps and iteration cap) and seed; evaluation
/// and episode length keep TrainerOptions' defaults, which are `sges train`'s.
TrainerOptions PaperTrainerOptions(const RlPreset& preset, std::uint64_t seed);

/// Returns the preset the authors' run script actually ran for env: the paper's, except on Ant-v2, whose
/// command lost its settings to a missing line continuation and so ran HalfCheetah-v2's eta, sigma, P, b, k
/// and Tw (with Ant-v2's budget and iteration cap). Throws std::invalid_argument naming env if it has no
/// preset.
RlPreset AuthorsCodePreset(const std::string& env);

/// Returns SGES's options as the authors' code ran env: PaperSgesOptions of AuthorsCodePreset(env) with
/// the sampler's feedback_lag on and EmptyGroup::kSkip; on Humanoid-v2 Gaussian-scaled directions (that
/// path does not rescale them to norm sqrt(n)); on Swimmer-v2 Mixing::kBlend.
SgesOptions AuthorsCodeSgesOptions(const std::string& env, std::uint64_t seed);

/// Returns the trainer options of those runs: PaperTrainerOptions with PairResets::kIndependent.
TrainerOptions AuthorsCodeTrainerOptions(const std::string& env, std::uint64_t seed);

/// Returns ARS V2-t's options (Mania et al. 2018) on preset's task: Gaussian directions, the elite b and
/// the division by the reward std of the preset, and plain SGD with the preset's eta (ARS's step size is
/// eta / (2 sigma)). Train it with PairResets::kIndependent, as ARS rolls out.
VanillaEsOptions ArsOptions(const RlPreset& preset, std::uint64_t seed);

}  // namespace sges::rl
