// The options of the authors' RL code (sges.py) for one task: strategy and trainer, from its preset.
#pragma once

#include <cstdint>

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

}  // namespace sges::rl
