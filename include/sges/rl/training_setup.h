// The options a training run is built from: a task's preset, then the values the user gave, as `sges train`
// and sges.rl.train assemble them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>

#include "sges/core/options_description.h"
#include "sges/rl/environment.h"
#include "sges/rl/trainer.h"
#include "sges/strategy_registry.h"

namespace sges::rl {

/// A training run's strategy settings, trainer options and initial policy.
struct TrainingSetup {
  StrategySettings strategy;  ///< For MakeStrategy: the preset's SGES options, then the values given.
  TrainerOptions trainer;     ///< The preset's trainer options, then the values given (checked).
  Eigen::VectorXd initial;    ///< The initial policy parameters (InitialPolicy); n = its size.
};

/// Returns true for the names MakeTrainingSetup takes as a preset: paper, authors-code and none.
bool IsTrainingPreset(const std::string& preset);

/// Returns the setup of algo on env at seed under preset, with given (option values by key: the trainer's
/// and the algorithm's; "seed" is ignored, seed gives it):
/// - paper: the task's preset (PresetFor) as the paper's algorithm runs it (PaperSgesOptions,
///   PaperTrainerOptions); authors-code: what the authors' code ran (AuthorsCodeSgesOptions, ...); none: the
///   paper's conventions with small P = 8, b = all, sigma = 0.02, eta = 0.01, k = 4, Tw = 2k unless warmup is
///   given, and 1e6 timesteps.
/// - algo "ars" is Vanilla ES ("es") with ARS V2-t's conventions: Gaussian directions, plain SGD steps and a
///   reset per rollout.
/// Throws OptionError for a refused value, std::invalid_argument for an unknown preset or a task without a
/// preset (paper, authors-code).
TrainingSetup MakeTrainingSetup(const Environment& env, const std::string& algo, const std::string& preset,
                                std::uint64_t seed, const std::map<std::string, OptionValue>& given);

}  // namespace sges::rl
