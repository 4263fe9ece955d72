#include "sges/rl/presets.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

namespace sges::rl {
namespace {

// The authors' settings as ../shared/paper/notes.md records them (its table of the sges.py runs) and the
// budgets of the paper's Table 2; a preset that drifts from them changes what `--preset paper` means.
// Humanoid's eta is the authors' 0.075 times sigma: their Humanoid estimate is not divided by sigma.
TEST(Presets, PaperTasksCarryTheAuthorsSettings) {
  struct Row {
    const char* env;
    double eta, sigma;
    int p, b, k, warmup, iterations;
    std::int64_t timesteps;
  };
  const Row rows[] = {
      {"HalfCheetah-v2", 0.003, 0.05, 16, 12, 12, 24, 600, 10'000'000},
      {"Swimmer-v2", 0.005, 0.15, 1, 1, 1, 4, 400, 500'000},
      {"Ant-v2", 0.001, 0.02, 60, 20, 20, 40, 600, 20'000'000},
      {"Humanoid-v2", 0.075 * 0.0075, 0.0075, 230, 230, 100, 100, 800, 30'000'000},
  };
  for (const Row& r : rows) {
    const RlPreset& p = PresetFor(r.env);
    EXPECT_TRUE(p.from_paper) << r.env;
    EXPECT_EQ(p.learning_rate, r.eta) << r.env;
    EXPECT_EQ(p.sigma, r.sigma) << r.env;
    EXPECT_EQ(p.num_directions, r.p) << r.env;
    EXPECT_EQ(p.num_elite, r.b) << r.env;
    EXPECT_EQ(p.subspace_dim, r.k) << r.env;
    EXPECT_EQ(p.warmup, r.warmup) << r.env;
    EXPECT_EQ(p.iterations, r.iterations) << r.env;
    EXPECT_EQ(p.timesteps, r.timesteps) << r.env;
  }
}

TEST(Presets, EveryPresetIsAValidTrainingSetting) {
  std::set<std::string> names;
  for (const RlPreset& p : Presets()) {
    EXPECT_TRUE(names.insert(p.env).second) << "two presets for " << p.env;
    EXPECT_GT(p.learning_rate, 0.0) << p.env;
    EXPECT_GT(p.sigma, 0.0) << p.env;
    EXPECT_GE(p.num_directions, 1) << p.env;
    EXPECT_GE(p.num_elite, 1) << p.env;
    EXPECT_LE(p.num_elite, p.num_directions) << p.env;
    EXPECT_GE(p.subspace_dim, 1) << p.env;
    EXPECT_GE(p.warmup, p.subspace_dim) << p.env;
    EXPECT_GE(p.iterations, 1) << p.env;
    EXPECT_GT(p.timesteps, 0) << p.env;
    EXPECT_EQ(&PresetFor(p.env), &p) << p.env;
  }
  EXPECT_EQ(names.size(), 6u);
  EXPECT_FALSE(PresetFor("Hopper-v2").from_paper);
  EXPECT_FALSE(PresetFor("Walker2d-v2").from_paper);
}

TEST(Presets, UnknownTaskIsNamed) {
  try {
    PresetFor("Pendulum-v0");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "preset: no preset for env 'Pendulum-v0'");
  }
}

}  // namespace
}  // namespace sges::rl
