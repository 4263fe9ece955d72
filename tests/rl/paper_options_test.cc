// The authors' RL options from a preset: each preset number in its own field, and the shared conventions.
#include "sges/rl/paper_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sges::rl {
namespace {

// A preset whose numbers all differ, so that a number put into another field shows.
RlPreset Distinct() { return {"Test-v0", 0.003, 0.05, 16, 12, 7, 24, 600, 10'000'000, true}; }

TEST(PaperOptions, SgesTakesEachPresetNumberIntoItsField) {
  const SgesOptions o = PaperSgesOptions(Distinct(), 42);
  EXPECT_EQ(o.es.seed, 42u);
  EXPECT_EQ(o.es.num_directions, 16);
  EXPECT_EQ(o.es.num_elite, 12);
  EXPECT_EQ(o.es.sigma, 0.05);
  EXPECT_EQ(o.step.learning_rate, 0.003);
  EXPECT_EQ(o.sampler.subspace_dim, 7);
  EXPECT_EQ(o.sampler.warmup, 24);
}

TEST(PaperOptions, SgesHasTheConventionsOfTheAuthorsRlCode) {
  // notes.md sections 2 and 5: momentum SGD, unit-norm directions, values over their std, the RL alpha rule.
  const SgesOptions o = PaperSgesOptions(Distinct(), 1);
  EXPECT_EQ(o.step.kind, StepKind::kMomentum);
  EXPECT_EQ(o.step.momentum, 0.9);
  EXPECT_EQ(o.es.normalization, Normalization::kExactNorm);
  EXPECT_TRUE(o.es.normalize_by_std);
  EXPECT_FALSE(o.es.inverse_covariance);
  EXPECT_EQ(o.sampler.exploration, Exploration::kFullSpace);
  EXPECT_EQ(o.sampler.alpha.alpha0, 0.5);
  EXPECT_EQ(o.sampler.alpha.delta, 1.05);
  EXPECT_EQ(o.sampler.alpha.alpha_max, 0.8);
  EXPECT_EQ(o.sampler.alpha.alpha_min, 0.1);
  EXPECT_TRUE(o.sampler.alpha.adaptive);
}

TEST(PaperOptions, VanillaEsIsSgesWithoutTheSubspace) {
  const SgesOptions s = PaperSgesOptions(Distinct(), 9);
  const VanillaEsOptions v = PaperVanillaEsOptions(Distinct(), 9);
  EXPECT_EQ(v.es.seed, s.es.seed);
  EXPECT_EQ(v.es.num_directions, s.es.num_directions);
  EXPECT_EQ(v.es.num_elite, s.es.num_elite);
  EXPECT_EQ(v.es.sigma, s.es.sigma);
  EXPECT_EQ(v.es.normalization, s.es.normalization);
  EXPECT_EQ(v.es.normalize_by_std, s.es.normalize_by_std);
  EXPECT_EQ(v.step.kind, s.step.kind);
  EXPECT_EQ(v.step.learning_rate, s.step.learning_rate);
  EXPECT_EQ(v.step.momentum, s.step.momentum);
}

TEST(PaperOptions, TrainerHasThePresetsBudget) {
  const TrainerOptions t = PaperTrainerOptions(Distinct(), 5);
  EXPECT_EQ(t.seed, 5u);
  EXPECT_EQ(t.max_timesteps, 10'000'000);
  EXPECT_EQ(t.max_iterations, 600);
  EXPECT_EQ(t.eval_every, TrainerOptions{}.eval_every);
  EXPECT_EQ(t.eval_episodes, TrainerOptions{}.eval_episodes);
  Refusal why;
  EXPECT_TRUE(t.IsValid(&why)) << why.Text();
}

TEST(PaperOptions, EveryPresetGivesOptionsTheFactoriesAccept) {
  for (const RlPreset& p : Presets()) {
    // The options' checks need a dimension above k.
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(std::max(64, p.subspace_dim + 1));
    SgesOptions s = PaperSgesOptions(p, 1);
    s.es.noise_table_size = NoiseTable::kBlockSize;
    VanillaEsOptions v = PaperVanillaEsOptions(p, 1);
    v.es.noise_table_size = NoiseTable::kBlockSize;
    EXPECT_NO_THROW(MakeSges(x0, s)) << p.env;
    EXPECT_NO_THROW(MakeVanillaEs(x0, v)) << p.env;
    Refusal why;
    EXPECT_TRUE(PaperTrainerOptions(p, 1).IsValid(&why)) << p.env << ": " << why.Text();
  }
}

// What the authors' code ran: the paper's options plus the feedback lag, the skipped update on an empty
// group and a reset per rollout; per task, the other settings of the RL issue (d, e, f).
TEST(AuthorsCodeOptions, AddTheAuthorsChoicesToThePapersOptions) {
  for (const char* env : {"HalfCheetah-v2", "Swimmer-v2", "Ant-v2", "Humanoid-v2"}) {
    SCOPED_TRACE(env);
    const SgesOptions paper = PaperSgesOptions(AuthorsCodePreset(env), 3);
    const SgesOptions o = AuthorsCodeSgesOptions(env, 3);
    EXPECT_TRUE(o.sampler.feedback_lag);
    EXPECT_EQ(o.sampler.alpha.empty_group, EmptyGroup::kSkip);
    EXPECT_EQ(o.sampler.mixing, std::string(env) == "Swimmer-v2" ? Mixing::kBlend : Mixing::kChoose);
    EXPECT_EQ(o.es.normalization,
              std::string(env) == "Humanoid-v2" ? Normalization::kGaussian : Normalization::kExactNorm);
    EXPECT_EQ(o.es.num_directions, paper.es.num_directions);
    EXPECT_EQ(o.step.learning_rate, paper.step.learning_rate);
    EXPECT_EQ(o.sampler.warmup, paper.sampler.warmup);
    const TrainerOptions t = AuthorsCodeTrainerOptions(env, 3);
    EXPECT_EQ(t.pair_resets, PairResets::kIndependent);
    EXPECT_EQ(t.max_timesteps, PresetFor(env).timesteps);
    EXPECT_EQ(PaperTrainerOptions(PresetFor(env), 3).pair_resets, PairResets::kShared);
  }
  EXPECT_FALSE(PaperSgesOptions(PresetFor("HalfCheetah-v2"), 3).sampler.feedback_lag);
}

// The authors' Ant command lost its settings, so Ant ran HalfCheetah's numbers with Ant's budget.
TEST(AuthorsCodeOptions, AntRunsHalfCheetahsNumbers) {
  const RlPreset ant = AuthorsCodePreset("Ant-v2"), cheetah = PresetFor("HalfCheetah-v2");
  EXPECT_EQ(ant.env, "Ant-v2");
  EXPECT_EQ(ant.learning_rate, cheetah.learning_rate);
  EXPECT_EQ(ant.sigma, cheetah.sigma);
  EXPECT_EQ(ant.num_directions, cheetah.num_directions);
  EXPECT_EQ(ant.num_elite, cheetah.num_elite);
  EXPECT_EQ(ant.subspace_dim, cheetah.subspace_dim);
  EXPECT_EQ(ant.warmup, cheetah.warmup);
  EXPECT_EQ(ant.timesteps, PresetFor("Ant-v2").timesteps);
  EXPECT_EQ(ant.iterations, PresetFor("Ant-v2").iterations);
  EXPECT_EQ(AuthorsCodePreset("HalfCheetah-v2").learning_rate, cheetah.learning_rate);
  EXPECT_THROW(AuthorsCodePreset("Pendulum-v0"), std::invalid_argument);
}

TEST(ArsOptions, AreVanillaEsWithGaussianDirectionsAndPlainSgd) {
  const VanillaEsOptions v = PaperVanillaEsOptions(Distinct(), 4);
  const VanillaEsOptions a = ArsOptions(Distinct(), 4);
  EXPECT_EQ(a.es.normalization, Normalization::kGaussian);
  EXPECT_EQ(a.step.kind, StepKind::kSgd);
  EXPECT_EQ(a.es.num_elite, v.es.num_elite);
  EXPECT_TRUE(a.es.normalize_by_std);
  EXPECT_EQ(a.step.learning_rate, v.step.learning_rate);
  EXPECT_EQ(a.es.sigma, v.es.sigma);
}

}  // namespace
}  // namespace sges::rl
