// The RL trainer on the real MuJoCo tasks: determinism across threads, a short Swimmer run, and the paper's
// options of the library against `sges train --preset paper`.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_support.h"
#include "rl/same_rows.h"
#include "scratch_dir.h"
#include "sges/es/factories.h"
#include "sges/mujoco/environments.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/presets.h"
#include "sges/rl/trainer.h"

namespace sges {
namespace {

// The paper's RL settings for env (notes.md section 5), on a smaller noise table than `sges train`'s.
std::unique_ptr<GradientEs> PaperSges(const std::string& env, int n, std::uint64_t seed) {
  SgesOptions o = rl::PaperSgesOptions(rl::PresetFor(env), seed);
  o.es.noise_table_size = std::int64_t{1} << 20;
  return MakeSges(Eigen::VectorXd::Zero(n), o);
}

std::vector<rl::TrainRecord> Train(const std::string& env_name, int threads, rl::TrainerOptions t,
                                   Eigen::VectorXd* weights) {
  auto env = mujoco::MakeEnvironment(env_name);
  const int n = env->observation_size() * env->action_size();
  auto ev = MakeEvaluator(threads);
  rl::Trainer trainer(std::move(env), PaperSges(env_name, n, 2016), t, ev.get());
  std::vector<rl::TrainRecord> rows;
  while (!trainer.Done()) rows.push_back(trainer.Step());
  *weights = trainer.strategy().current();
  return rows;
}

TEST(MujocoTraining, SameRunForOneAndTwoThreads) {
  for (const char* env : {"HalfCheetah-v2", "Ant-v2"}) {
    rl::TrainerOptions t;
    t.seed = 5;
    t.max_iterations = 2;
    t.episode_steps = 50;  // Ant episodes still end early at random: uneven work per candidate
    t.eval_every = 2;
    t.eval_episodes = 2;
    Eigen::VectorXd w1, w2;
    const auto a = Train(env, 1, t, &w1);
    const auto b = Train(env, 2, t, &w2);
    rl::testing::ExpectSameRows(a, b, env);
    EXPECT_EQ(w1, w2) << env;
  }
}

TEST(MujocoTraining, ShortSwimmerTrainingImprovesItsReturn) {
  // Swimmer with the paper's preset (P = 1, k = 1), 40 iterations of 2 full episodes (80000 steps).
  // Measured with this seed: evaluation return -14.8 at iteration 5 and 63.4 at iteration 40. Required: at
  // least +20 over the evaluation at iteration 5, a third of the measured gain.
  rl::TrainerOptions t;
  t.seed = 2016;
  t.max_iterations = 40;
  t.eval_every = 5;
  t.eval_episodes = 3;
  Eigen::VectorXd w;
  const auto rows = Train("Swimmer-v2", 2, t, &w);
  ASSERT_EQ(rows.size(), 40u);
  std::cout << "Swimmer evaluation return: " << rows[4].eval.mean << " at iteration 5, "
            << rows.back().eval.mean << " at iteration 40\n";
  EXPECT_EQ(rows.back().timesteps, 80000);
  EXPECT_GT(rows.back().eval.mean, rows[4].eval.mean + 20.0)
      << "from " << rows[4].eval.mean << " to " << rows.back().eval.mean;
}

// `sges train --preset paper` is rl::PaperSgesOptions (--algo sges) or rl::PaperVanillaEsOptions (--algo es)
// with rl::PaperTrainerOptions: the command line's policy is bit for bit the library's. Swimmer-v2's preset
// (P = 1, Tw = 4) over 8 iterations, half of them past SGES's warm-up.
TEST(MujocoTraining, SgesTrainPresetPaperRunsThePaperOptions) {
  const rl::RlPreset& preset = rl::PresetFor("Swimmer-v2");
  for (const std::string algo : {"sges", "es"}) {
    const std::filesystem::path dir = sges_test::ScratchDir("sges_paper_options") / algo;
    const sges_test::Outcome cli = sges_test::Sges(
        "train --env Swimmer-v2 --algo " + algo +
        " --preset paper --seed 3 --iterations 8 --eval-episodes 0 --threads 2 --quiet --out " +
        dir.string());
    ASSERT_EQ(cli.status, 0) << cli.output;
    const rl::Policy policy =
        rl::Policy::FromJson(nlohmann::json::parse(sges_test::ReadFile(dir / "policy.json")));

    auto env = mujoco::MakeEnvironment("Swimmer-v2");
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(env->observation_size() * env->action_size());
    rl::TrainerOptions t = rl::PaperTrainerOptions(preset, 3);
    t.max_iterations = 8;
    t.eval_episodes = 0;
    auto ev = MakeEvaluator(2);
    rl::Trainer trainer(std::move(env),
                        algo == "sges" ? MakeSges(x0, rl::PaperSgesOptions(preset, 3))
                                       : MakeVanillaEs(x0, rl::PaperVanillaEsOptions(preset, 3)),
                        t, ev.get());
    while (!trainer.Done()) trainer.Step();
    EXPECT_EQ(trainer.strategy().iteration(), 8) << algo;
    EXPECT_EQ(policy.weights, trainer.strategy().current()) << algo;
    EXPECT_NE(policy.weights, x0) << algo << ": the policy did not move";
  }
}

}  // namespace
}  // namespace sges
