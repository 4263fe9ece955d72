// Each task's step reward equals its gym formula recomputed from the state before and after the step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mujoco_test_support.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTaskTest;
using testing::MujocoTest;

// What the formulas read from the state before the step.
struct Before {
  double qpos0 = 0.0;    // x of the planar tasks and Swimmer.
  double torso_x = 0.0;  // Ant: xpos[torso][0].
  double com_x = 0.0;    // Humanoid: body_mass-weighted mean of xipos[:, 0].
};

double ComX(const mjModel* m, const mjData* d) {
  double num = 0.0, den = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    num += m->body_mass[b] * d->xipos[3 * b];
    den += m->body_mass[b];
  }
  return num / den;
}

Before Snapshot(const MujocoEnv& env) {
  return {env.data()->qpos[0], env.data()->xpos[3], ComX(env.model(), env.data())};
}

double SumSq(const double* x, int n, double clip = INFINITY) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = std::clamp(x[i], -clip, clip);
    s += v * v;
  }
  return s;
}

// The reference's reward formulas, written independently of the library.
double ExpectedReward(const std::string& name, const Before& b, const MujocoEnv& env,
                      const Eigen::VectorXd& a) {
  const mjModel* m = env.model();
  const mjData* d = env.data();
  const double dt = m->opt.timestep * env.frame_skip();
  const double a2 = a.squaredNorm();
  if (name == "HalfCheetah-v2") return (d->qpos[0] - b.qpos0) / dt - 0.1 * a2;
  if (name == "Swimmer-v2") return (d->qpos[0] - b.qpos0) / dt - 1e-4 * a2;
  if (name == "Ant-v2") {
    return (d->xpos[3] - b.torso_x) / dt - 0.5 * a2 - 0.5e-3 * SumSq(d->cfrc_ext, 6 * m->nbody, 1.0) + 1.0;
  }
  if (name == "Humanoid-v2") {
    const double ctrl = 0.1 * SumSq(a.data(), static_cast<int>(a.size()), 0.4);
    const double impact = std::min(0.5e-6 * SumSq(d->cfrc_ext, 6 * m->nbody), 10.0);
    return 1.25 * (ComX(m, d) - b.com_x) / dt - ctrl - impact + 5.0;
  }
  if (name == "Hopper-v2" || name == "Walker2d-v2") return (d->qpos[0] - b.qpos0) / dt + 1.0 - 1e-3 * a2;
  ADD_FAILURE() << "no formula for " << name;
  return NAN;
}

class RewardTest : public MujocoTaskTest {};

TEST_P(RewardTest, StepRewardEqualsTheFormulaOfTheStateBeforeAndAfter) {
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 3);
  // Actions up to 1.5x the ctrlrange: MuJoCo clamps them, the costs see them raw (Humanoid: clipped).
  for (int t = 0; t < 12; ++t) {
    const Eigen::VectorXd a = testing::TestAction(*env, t, 1.5);
    const Before before = Snapshot(*env);
    const rl::StepResult r = env->Step(a, obs);
    ASSERT_FALSE(r.unstable);
    const double expected = ExpectedReward(GetParam(), before, *env, a);
    EXPECT_NEAR(r.reward, expected, 1e-9 * (1.0 + std::abs(expected))) << "step " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllTasks, RewardTest, ::testing::ValuesIn(testing::AllTaskNames()),
                         testing::TaskTestName);

class ControlCostTest : public MujocoTest {};

// Two environments of one task reset alike, to step one with an action and the other with its clipped copy.
struct Twins {
  explicit Twins(const std::string& name)
      : raw(testing::MakeMujocoEnv(name)),
        clipped(testing::MakeMujocoEnv(name)),
        obs(raw->observation_size()) {
    Reset();
  }
  void Reset() {
    raw->Reset(5, obs);
    clipped->Reset(5, obs);
  }
  std::unique_ptr<MujocoEnv> raw, clipped;
  Eigen::VectorXd obs;
};

TEST_F(ControlCostTest, HumanoidChargesTheActionClippedToPointFour) {
  Twins twins("Humanoid-v2");
  auto& [raw, clipped, obs] = twins;
  const Eigen::VectorXd a = testing::TestAction(*raw, 0, 3.0);
  const Eigen::VectorXd a_clipped = a.cwiseMax(-0.4).cwiseMin(0.4);
  ASSERT_GT((a - a_clipped).norm(), 0.1);
  // MuJoCo clamps ctrl to the same values, so the physics and hence the whole reward agree bitwise.
  EXPECT_EQ(raw->Step(a, obs).reward, clipped->Step(a_clipped, obs).reward);
  // The cost is at most 0.1 * 17 * 0.16 = 0.272 per step.
  const Eigen::VectorXd big = Eigen::VectorXd::Constant(17, 100.0);
  twins.Reset();
  const double r_big = raw->Step(big, obs).reward;
  const double r_edge = clipped->Step(Eigen::VectorXd::Constant(17, 0.4), obs).reward;
  EXPECT_EQ(r_big, r_edge);
}

TEST_F(ControlCostTest, AntChargesTheRawAction) {
  Twins twins("Ant-v2");
  auto& [raw, clipped, obs] = twins;
  const Eigen::VectorXd a = testing::TestAction(*raw, 0, 3.0);
  const Eigen::VectorXd a_clipped = a.cwiseMax(-1.0).cwiseMin(1.0);
  const double difference = raw->Step(a, obs).reward - clipped->Step(a_clipped, obs).reward;
  EXPECT_NEAR(difference, -0.5 * (a.squaredNorm() - a_clipped.squaredNorm()), 1e-9);
}

}  // namespace
}  // namespace sges::mujoco
