// The RL trainer on the real MuJoCo tasks: determinism across threads and a short Swimmer run.
#include <gtest/gtest.h>

#include <iostream>

#include "sges/es/factories.h"
#include "sges/mujoco/environments.h"
#include "sges/rl/presets.h"
#include "sges/rl/trainer.h"

namespace sges {
namespace {

// The paper's RL settings for env (notes.md section 5), as `sges train --preset paper` builds them.
std::unique_ptr<GradientEs> PaperSges(const std::string& env, int n, std::uint64_t seed) {
  const rl::RlPreset& p = rl::PresetFor(env);
  SgesOptions o;
  o.es.seed = seed;
  o.es.num_directions = p.num_directions;
  o.es.num_elite = p.num_elite;
  o.es.sigma = p.sigma;
  o.es.normalize_by_std = true;
  o.es.normalization = Normalization::kExactNorm;
  o.es.noise_table_size = std::int64_t{1} << 20;
  o.sampler.subspace_dim = p.subspace_dim;
  o.sampler.warmup = p.warmup;
  o.sampler.alpha = AlphaRuleOptions{0.5, 1.05, 0.8, 0.1, true};
  o.step.kind = StepKind::kMomentum;
  o.step.learning_rate = p.learning_rate;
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
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].timesteps, b[i].timesteps) << env;
      EXPECT_EQ(a[i].train_return_mean, b[i].train_return_mean) << env;
      EXPECT_EQ(a[i].eval.episodes, b[i].eval.episodes) << env;
      if (a[i].eval.episodes > 0) {
        EXPECT_EQ(a[i].eval.mean, b[i].eval.mean) << env;
      }
    }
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

}  // namespace
}  // namespace sges
