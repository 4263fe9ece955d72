// Engine warnings end the episode as unstable; engine errors become exceptions; nothing aborts.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "mujoco_test_support.h"
#include "sges/mujoco/error.h"
#include "sges/mujoco/gym_tasks.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTaskTest;
using testing::MujocoTest;

class StabilityTest : public MujocoTaskTest {};

TEST_P(StabilityTest, NanActionEndsTheEpisodeAsUnstableWithAFiniteObservation) {
  AllowWarnings();
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 1);
  Eigen::VectorXd action = Eigen::VectorXd::Zero(env->action_size());
  action[0] = std::numeric_limits<double>::quiet_NaN();
  const rl::StepResult r = env->Step(action, obs);
  EXPECT_TRUE(r.unstable);
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(obs.allFinite());
  EXPECT_TRUE(env->episode_stats().unstable);
  EXPECT_GT(env->episode_stats().warnings[mjWARN_BADCTRL], 0);
  EXPECT_GT(WarningsSinceStart(), 0u) << "the warning hook saw it";
  // The episode stays unstable until the next Reset, even if no new warning is counted.
  EXPECT_TRUE(env->Step(action, obs).unstable);
  EXPECT_TRUE(env->Step(Eigen::VectorXd::Zero(env->action_size()), obs).unstable);
  // The instance stays usable: a new episode is clean.
  env->Reset(2, obs);
  EXPECT_FALSE(env->Step(Eigen::VectorXd::Zero(env->action_size()), obs).unstable);
}

TEST_P(StabilityTest, DivergingVelocityEndsTheEpisodeAsUnstable) {
  AllowWarnings();
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 1);
  env->mutable_data()->qvel[env->model()->nv - 1] = 1e12;  // Beyond mjMAXVAL: MuJoCo warns and resets.
  const rl::StepResult r = env->Step(Eigen::VectorXd::Zero(env->action_size()), obs);
  EXPECT_TRUE(r.unstable);
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(obs.allFinite());
  EXPECT_GT(env->episode_stats().warnings[mjWARN_BADQVEL], 0);
}

TEST_P(StabilityTest, HugeActionGivesANonFiniteRewardAndIsReportedUnstable) {
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 1);
  // MuJoCo clamps ctrl, so the physics is fine, but the quadratic control cost overflows (except for
  // Humanoid, whose cost uses the clipped action).
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(env->action_size(), 1e200);
  const rl::StepResult r = env->Step(action, obs);
  EXPECT_TRUE(obs.allFinite());
  if (GetParam() == "Humanoid-v2") {
    EXPECT_FALSE(r.unstable);
    EXPECT_TRUE(std::isfinite(r.reward));
  } else {
    EXPECT_TRUE(r.unstable);
    EXPECT_TRUE(r.done);
  }
}

INSTANTIATE_TEST_SUITE_P(AllTasks, StabilityTest, ::testing::ValuesIn(testing::AllTaskNames()),
                         testing::TaskTestName);

class EngineErrorTest : public MujocoTest {};

// A copy of the HalfCheetah model whose integrator is invalid: mj_step calls mju_error.
ModelPtr BrokenModel() {
  ModelPtr good = LoadModelFile("half_cheetah.xml");
  mjModel* copy = mj_copyModel(nullptr, good.get());
  copy->opt.integrator = 99;
  return ModelPtr(copy, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

TEST_F(EngineErrorTest, AnEngineErrorInMjStepThrowsErrorInsteadOfExiting) {
  ModelPtr model = BrokenModel();
  DataPtr data = MakeData(model.get());
  try {
    GuardedStep(model.get(), data.get(), 3);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Invalid integrator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mj_step"), std::string::npos) << e.what();
  }
  // Guards nest and unwind cleanly: later calls on this thread work.
  GuardedResetData(model.get(), data.get());
  GuardedForward(model.get(), data.get());
  EXPECT_EQ(ThreadUnguardedErrorCount(), 0u);
}

TEST_F(EngineErrorTest, AnEnvironmentNeedsAResetAfterAnEngineError) {
  MujocoEnv env(BrokenModel(), GymTaskSpec("HalfCheetah-v2"));
  Eigen::VectorXd obs(env.observation_size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.action_size());
  env.Reset(1, obs);  // mj_forward does not look at the integrator.
  EXPECT_THROW(env.Step(zero, obs), Error);
  EXPECT_THROW(env.Step(zero, obs), std::logic_error);
  env.Reset(1, obs);
  EXPECT_THROW(env.Step(zero, obs), Error);
}

TEST_F(EngineErrorTest, EngineErrorsOnManyThreadsAreEachThrownOnTheirOwnThread) {
  ModelPtr model = BrokenModel();
  ModelPtr good = LoadModelFile("half_cheetah.xml");
  std::atomic<int> thrown{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      DataPtr bad = MakeData(model.get());
      DataPtr ok = MakeData(good.get());
      for (int i = 0; i < 50; ++i) {
        try {
          GuardedStep(t % 2 == 0 ? model.get() : good.get(), t % 2 == 0 ? bad.get() : ok.get(), 2);
        } catch (const Error&) {
          ++thrown;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(thrown.load(), 100);
}

}  // namespace
}  // namespace sges::mujoco
