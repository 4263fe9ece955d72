#include "sges/rl/presets.h"

#include <stdexcept>

namespace sges::rl {

const std::vector<RlPreset>& Presets() {
  // Paper rows from ../shared/paper/notes.md section 5 (eta, sigma, P, b, k, Tw, iterations) and Table 2
  // (timesteps), except Humanoid's eta: the authors' 0.075 (5.0 in ARS's units) did not learn here, and
  // 0.0005 (0.033 in ARS's units, near ARS's own Humanoid step 0.02) did on five seeds (docs/rl_results.md).
  // Hopper and Walker2d are not in the paper: ARS V2-t's published settings (Mania et al.
  // 2018, Table 9: step 0.01/0.025, noise 0.025/0.01, N 8/40, b 4/30) with k = b and Tw = 2k. ARS does not
  // divide its estimate by the noise scale and our estimator divides by 2 sigma, so ARS's step alpha is
  // eta = 2 sigma alpha here: 0.0005 for both (using ARS's step as eta, as before 2026-12-16, ended at 81-285
  // on Hopper and -24 on Walker2d after 1e6 timesteps, against 1028-1092 and 1032; docs/rl_results.md).
  static const std::vector<RlPreset> presets = {
      {"HalfCheetah-v2", 0.003, 0.05, 16, 12, 12, 24, 600, 10'000'000, true, ""},
      {"Swimmer-v2", 0.005, 0.15, 1, 1, 1, 4, 400, 500'000, true, ""},
      {"Ant-v2", 0.001, 0.02, 60, 20, 20, 40, 600, 20'000'000, true, ""},
      {"Humanoid-v2", 0.0005, 0.0075, 230, 230, 100, 100, 800, 30'000'000, true,
       "eta is 0.0005, not the authors' 0.075 (5.0 in ARS's units, 170-300 times the other tasks'), "
       "which did not learn here in 8e6 timesteps; 0.0005 reached evaluation returns of 4939, 4731, 1821, "
       "4579 and 4434 at 3e7 on seeds 2016 to 2020 (docs/rl_results.md); --lr 0.075 runs the authors' value"},
      {"Hopper-v2", 0.0005, 0.025, 8, 4, 4, 8, 1000, 1'000'000, false, ""},
      {"Walker2d-v2", 0.0005, 0.01, 40, 30, 30, 60, 1000, 10'000'000, false, ""},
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
