// The settings of the paper's RL runs (the authors' sges.py), per task.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sges::rl {

/// Hyper-parameters of one task's training run.
struct RlPreset {
  std::string env;         ///< Gym id.
  double learning_rate;    ///< eta of momentum SGD.
  double sigma;            ///< Perturbation scale.
  int num_directions;      ///< P.
  int num_elite;           ///< b.
  int subspace_dim;        ///< k.
  int warmup;              ///< Tw.
  int iterations;          ///< Iteration cap of the authors' runs.
  std::int64_t timesteps;  ///< Budget of the paper's Table 2.
  bool from_paper;         ///< False for tasks the paper did not run (our settings, after ARS).
};

/// Returns the presets of the six tasks.
const std::vector<RlPreset>& Presets();
/// Returns the preset of env; throws std::invalid_argument naming env if there is none.
const RlPreset& PresetFor(const std::string& env);

}  // namespace sges::rl
