#include "sges/rl/presets.h"

#include <stdexcept>

namespace sges::rl {

const std::vector<RlPreset>& Presets() {
  // The paper's rows are the settings of the authors' run script (eta, sigma, P, b, k, Tw, iterations) with
  // Table 2's budgets. eta is in this library's convention, g = sum (r+ - r-) eps / (2 b sigma): the authors'
  // Humanoid path leaves out the division by sigma, so their 0.075 is 0.075 sigma here.
  // Hopper and Walker2d are not in the paper: ARS V2-t's published settings (Mania et al. 2018, Table 9:
  // step 0.01 and 0.025, noise 0.025 and 0.01, N 8 and 40, b 4 and 30) with k = b and Tw = 2k. ARS does not
  // divide its estimate by the noise scale either, so its step alpha is eta = 2 sigma alpha here: 0.0005 for
  // both.
  static const std::vector<RlPreset> presets = {
      {"HalfCheetah-v2", 0.003, 0.05, 16, 12, 12, 24, 600, 10'000'000, true},
      {"Swimmer-v2", 0.005, 0.15, 1, 1, 1, 4, 400, 500'000, true},
      {"Ant-v2", 0.001, 0.02, 60, 20, 20, 40, 600, 20'000'000, true},
      {"Humanoid-v2", 0.075 * 0.0075, 0.0075, 230, 230, 100, 100, 800, 30'000'000, true},
      {"Hopper-v2", 0.0005, 0.025, 8, 4, 4, 8, 1000, 1'000'000, false},
      {"Walker2d-v2", 0.0005, 0.01, 40, 30, 30, 60, 1000, 10'000'000, false},
  };
  return presets;
}

const RlPreset& PresetFor(const std::string& env) {
  for (const RlPreset& p : Presets()) {
    if (p.env == env) return p;
  }
  throw std::invalid_argument("preset: no preset for env '" + env + "'");
}

}  // namespace sges::rl
