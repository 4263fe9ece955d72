// Termination rules at their boundaries (gym 0.15.3 v2 semantics: which inequalities are strict).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mujoco_test_support.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTest;

constexpr double kEps = 1e-9;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

class TerminationTest : public MujocoTest {
 protected:
  // A freshly reset, healthy instance of the task.
  std::unique_ptr<MujocoEnv> Fresh(const std::string& name) {
    testing::EnvAndObservation fresh = testing::ResetMujocoEnv(name, 11);
    EXPECT_FALSE(fresh.env->Terminated()) << name << " is terminal right after Reset";
    return std::move(fresh.env);
  }
  // Terminated() with qpos[i] (or qvel[i] when vel) set to value on a fresh instance.
  bool TerminalWith(const std::string& name, int i, double value, bool vel = false) {
    std::unique_ptr<MujocoEnv> env = Fresh(name);
    (vel ? env->mutable_data()->qvel : env->mutable_data()->qpos)[i] = value;
    return env->Terminated();
  }
};

TEST_F(TerminationTest, HalfCheetahAndSwimmerNeverTerminate) {
  for (const char* name : {"HalfCheetah-v2", "Swimmer-v2"}) {
    EXPECT_FALSE(TerminalWith(name, 1, -50.0)) << name;
    EXPECT_FALSE(TerminalWith(name, 2, 1e6)) << name;
    EXPECT_FALSE(TerminalWith(name, 0, kNan, true)) << name;
  }
}

TEST_F(TerminationTest, AntIsHealthyForHeightInTheClosedInterval0Point2To1AndFiniteState) {
  EXPECT_FALSE(TerminalWith("Ant-v2", 2, 0.2));
  EXPECT_TRUE(TerminalWith("Ant-v2", 2, 0.2 - kEps));
  EXPECT_FALSE(TerminalWith("Ant-v2", 2, 1.0));
  EXPECT_TRUE(TerminalWith("Ant-v2", 2, 1.0 + kEps));
  EXPECT_TRUE(TerminalWith("Ant-v2", 7, std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(TerminalWith("Ant-v2", 13, kNan, true));
  EXPECT_FALSE(TerminalWith("Ant-v2", 13, 1e6, true)) << "no bound on velocities";
}

TEST_F(TerminationTest, HumanoidEndsBelowHeight1OrAbove2WithoutFinitenessCheck) {
  EXPECT_FALSE(TerminalWith("Humanoid-v2", 2, 1.0));
  EXPECT_TRUE(TerminalWith("Humanoid-v2", 2, 1.0 - kEps));
  EXPECT_FALSE(TerminalWith("Humanoid-v2", 2, 2.0));
  EXPECT_TRUE(TerminalWith("Humanoid-v2", 2, 2.0 + kEps));
  EXPECT_FALSE(TerminalWith("Humanoid-v2", 0, kNan, true));
}

TEST_F(TerminationTest, HopperNeedsHeightAbove0Point7AngleBelow0Point2AndStateBelow100) {
  EXPECT_TRUE(TerminalWith("Hopper-v2", 1, 0.7));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 1, 0.7 + kEps));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 1, 150.0)) << "s[1] is excluded from the |s[2:]| < 100 test";
  EXPECT_TRUE(TerminalWith("Hopper-v2", 2, 0.2));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 2, 0.2 - kEps));
  EXPECT_TRUE(TerminalWith("Hopper-v2", 2, -0.2));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 2, -0.2 + kEps));
  EXPECT_TRUE(TerminalWith("Hopper-v2", 3, 100.0));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 3, 100.0 - kEps));
  EXPECT_TRUE(TerminalWith("Hopper-v2", 5, -100.0, true));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 5, -100.0 + kEps, true));
  EXPECT_FALSE(TerminalWith("Hopper-v2", 0, 1e3)) << "x is not bounded";
  EXPECT_TRUE(TerminalWith("Hopper-v2", 0, 1e3, true)) << "s[6] = qvel[0] is bounded";
  EXPECT_TRUE(TerminalWith("Hopper-v2", 2, 1e3, true)) << "s[8] = qvel[2] is bounded";
  EXPECT_TRUE(TerminalWith("Hopper-v2", 0, kNan));
}

TEST_F(TerminationTest, Walker2dNeedsHeightInOpenInterval0Point8To2AndAngleInOpenIntervalMinus1To1) {
  EXPECT_TRUE(TerminalWith("Walker2d-v2", 1, 0.8));
  EXPECT_FALSE(TerminalWith("Walker2d-v2", 1, 0.8 + kEps));
  EXPECT_TRUE(TerminalWith("Walker2d-v2", 1, 2.0));
  EXPECT_FALSE(TerminalWith("Walker2d-v2", 1, 2.0 - kEps));
  EXPECT_TRUE(TerminalWith("Walker2d-v2", 2, 1.0));
  EXPECT_FALSE(TerminalWith("Walker2d-v2", 2, 1.0 - kEps));
  EXPECT_TRUE(TerminalWith("Walker2d-v2", 2, -1.0));
  EXPECT_FALSE(TerminalWith("Walker2d-v2", 2, -1.0 + kEps));
  EXPECT_FALSE(TerminalWith("Walker2d-v2", 3, 1e3, true)) << "no bound on velocities";
}

TEST_F(TerminationTest, StepReportsDoneFromTheStateItReaches) {
  struct Case {
    const char* name;
    int qpos_index;
    double value;
  };
  // Each value is far enough outside the healthy range that one step cannot bring it back.
  for (const Case& c : {Case{"Ant-v2", 2, 1.5}, Case{"Humanoid-v2", 2, 2.5}, Case{"Hopper-v2", 2, 0.5},
                        Case{"Walker2d-v2", 2, 1.5}}) {
    std::unique_ptr<MujocoEnv> env = Fresh(c.name);
    Eigen::VectorXd obs(env->observation_size());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env->action_size());
    EXPECT_FALSE(env->Step(zero, obs).done) << c.name;
    env->mutable_data()->qpos[c.qpos_index] = c.value;
    const rl::StepResult r = env->Step(zero, obs);
    EXPECT_TRUE(r.done) << c.name;
    EXPECT_FALSE(r.unstable) << c.name;
    EXPECT_TRUE(std::isfinite(r.reward)) << c.name;
  }
}

TEST_F(TerminationTest, HalfCheetahRunsTheFullThousandSteps) {
  std::unique_ptr<MujocoEnv> env = Fresh("HalfCheetah-v2");
  Eigen::VectorXd obs(env->observation_size());
  for (int t = 0; t < env->max_episode_steps(); ++t) {
    ASSERT_FALSE(env->Step(testing::TestAction(*env, t), obs).done) << t;
  }
  EXPECT_EQ(env->episode_stats().steps, 1000);
}

}  // namespace
}  // namespace sges::mujoco
