// A task of one's own: a TaskSpec over a model file, its observation, reward and health, and its checks.
#include "sges/mujoco/task_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "mujoco_test_support.h"
#include "sges/mujoco/gym_tasks.h"
#include "throws.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTest;
using Field = ObservationPart::Field;
using Term = RewardTerm::Kind;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// A hopper that is paid for the speed of its foot, sees all of qpos and qvel clipped to 5, and is healthy
// while its height qpos[1] stays in (1, 2); the model is given by its path, as a user's own would be.
TaskSpec FootRace() {
  return {.name = "FootRace-v0",
          .model_file = FindModelFile("hopper.xml"),
          .frame_skip = 2,
          .timestep = 0.002,
          .nq = 6,
          .nv = 6,
          .nu = 3,
          .nbody = 5,
          .observation = {{.field = Field::kQpos}, {.field = Field::kQvel, .clip = 5.0}},
          .forward = {.kind = ForwardCoordinate::Kind::kBodyOrigin, .body = "foot"},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 2.0},
                     {.kind = Term::kControlCost, .weight = 0.5},
                     {.kind = Term::kAliveBonus, .weight = 0.25}},
          .healthy = {{.first = 1, .low = 1.0, .high = 2.0}},
          .max_episode_steps = 300};
}

class TaskSpecTest : public MujocoTest {};

TEST_F(TaskSpecTest, AUsersSpecOverAModelPathRunsWithItsOwnObservationRewardAndLimits) {
  MujocoEnv env(FootRace());
  EXPECT_EQ(env.name(), "FootRace-v0");
  EXPECT_EQ(env.observation_size(), 12);
  EXPECT_EQ(ObservationSize(env.spec()), 12);
  EXPECT_EQ(env.action_size(), 3);
  EXPECT_EQ(env.max_episode_steps(), 300);
  EXPECT_DOUBLE_EQ(env.dt(), 0.004);
  const int foot = mj_name2id(env.model(), mjOBJ_BODY, "foot");
  ASSERT_GT(foot, 0);

  Eigen::VectorXd obs(env.observation_size());
  env.Reset(5, obs);
  for (int t = 0; t < 10; ++t) {
    const Eigen::VectorXd a = testing::TestAction(env, t, 1.5);
    const double x_before = env.data()->xpos[3 * foot];
    const rl::StepResult r = env.Step(a, obs);
    const mjData* d = env.data();
    EXPECT_NEAR(r.reward, 2.0 * (d->xpos[3 * foot] - x_before) / 0.004 - 0.5 * a.squaredNorm() + 0.25, 1e-9)
        << "step " << t;
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(obs[i], d->qpos[i]);
      EXPECT_EQ(obs[6 + i], std::clamp(d->qvel[i], -5.0, 5.0));
    }
  }
}

TEST_F(TaskSpecTest, TheHealthyRangesAndTerminateWhenUnhealthyMakeTheTerminationRule) {
  TaskSpec spec = FootRace();
  MujocoEnv env(spec);
  Eigen::VectorXd obs(env.observation_size());
  env.Reset(5, obs);
  EXPECT_TRUE(env.Healthy());
  env.mutable_data()->qpos[1] = 1.0;  // The open range (1, 2) excludes its bounds.
  EXPECT_FALSE(env.Healthy());
  EXPECT_TRUE(env.Terminated());

  spec.terminate_when_unhealthy = false;
  MujocoEnv endless(spec);
  endless.Reset(5, obs);
  endless.mutable_data()->qpos[1] = 1.0;
  EXPECT_FALSE(endless.Healthy());
  EXPECT_FALSE(endless.Terminated());
}

TEST_F(TaskSpecTest, NanFailsAnOpenRangePassesAClosedOneAndFailsTheFinitenessTest) {
  auto healthy_with_nan_height = [](bool closed, bool needs_finite) {
    TaskSpec spec = FootRace();
    spec.healthy[0].closed = closed;
    spec.healthy_needs_finite_state = needs_finite;
    MujocoEnv env(std::move(spec));
    Eigen::VectorXd obs(env.observation_size());
    env.Reset(5, obs);
    env.mutable_data()->qpos[1] = kNan;
    return env.Healthy();
  };
  EXPECT_FALSE(healthy_with_nan_height(false, false));
  EXPECT_TRUE(healthy_with_nan_height(true, false)) << "gym v2's Humanoid: done = z < 1 or z > 2";
  EXPECT_FALSE(healthy_with_nan_height(true, true));
}

// cfrc_ext is never computed by Step (no mj_rnePostConstraint), so a value set by hand stays for the step.
TEST_F(TaskSpecTest, ContactCostsClipEachEntryOrCapTheTotal) {
  struct Case {
    const char* name;
    double value;     // Written to every cfrc_ext entry.
    double expected;  // The cost it adds.
  };
  // Ant: 0.5e-3 * 84 entries * clip(3, -1, 1)^2. Humanoid: min(0.5e-6 * 84 * 1e8, 10).
  for (const Case& c : {Case{"Ant-v2", 3.0, 0.5e-3 * 84}, Case{"Humanoid-v2", 1e4, 10.0}}) {
    MujocoEnv plain(GymTaskSpec(c.name));
    MujocoEnv touched(GymTaskSpec(c.name));
    Eigen::VectorXd obs(plain.observation_size());
    plain.Reset(2, obs);
    touched.Reset(2, obs);
    const int n = 6 * touched.model()->nbody;
    std::fill(touched.mutable_data()->cfrc_ext, touched.mutable_data()->cfrc_ext + n, c.value);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plain.action_size());
    const double difference = plain.Step(zero, obs).reward - touched.Step(zero, obs).reward;
    EXPECT_NEAR(difference, c.expected, 1e-9) << c.name;
    EXPECT_EQ(obs[obs.size() - 1], std::string(c.name) == "Ant-v2" ? 1.0 : c.value) << c.name << ": obs clip";
  }
}

// Returns the message of the std::invalid_argument that building spec throws ("" if none).
std::string Refusal(TaskSpec spec) {
  try {
    MujocoEnv env(std::move(spec));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_F(TaskSpecTest, ASpecThatDoesNotFitItsModelIsRefusedNamingTheTaskAndField) {
  EXPECT_EQ(Refusal(FootRace()), "");
  auto with = [](auto change) {
    TaskSpec spec = FootRace();
    change(spec);
    return Refusal(std::move(spec));
  };
  EXPECT_EQ(with([](TaskSpec& s) { s.nq = 7; }),
            "FootRace-v0 needs a model with nq=7 nv=6 nu=3 nbody=5, got nq=6 nv=6 nu=3 nbody=5");
  EXPECT_EQ(with([](TaskSpec& s) { s.timestep = 0.01; }),
            "FootRace-v0 needs a model with timestep=0.010000, got 0.002000");
  EXPECT_EQ(with([](TaskSpec& s) { s.frame_skip = 0; }), "FootRace-v0: frame_skip must be at least 1");
  EXPECT_EQ(with([](TaskSpec& s) { s.observation[1].skip = 7; }),
            "FootRace-v0: observation[1].skip = 7 is outside [0, 6]");
  EXPECT_EQ(with([](TaskSpec& s) { s.observation[0].field = static_cast<Field>(9); }),
            "FootRace-v0: observation[0].field = 9 is not an ObservationPart::Field");
  EXPECT_EQ(with([](TaskSpec& s) { s.forward.body = "tail"; }),
            "FootRace-v0: forward.body 'tail' is no body of the model");
  EXPECT_EQ(with([](TaskSpec& s) { s.forward = {.qpos_index = 6}; }),
            "FootRace-v0: forward.qpos_index = 6 is outside [0, nq = 6)");
  EXPECT_EQ(with([](TaskSpec& s) { s.forward.kind = static_cast<ForwardCoordinate::Kind>(3); }),
            "FootRace-v0: forward.kind = 3 is not a ForwardCoordinate::Kind");
  EXPECT_EQ(with([](TaskSpec& s) { s.reward[2].kind = static_cast<Term>(-1); }),
            "FootRace-v0: reward[2].kind = -1 is not a RewardTerm::Kind");
  EXPECT_EQ(with([](TaskSpec& s) { s.healthy.push_back({.first = 10, .count = 3}); }),
            "FootRace-v0: healthy[1]: entries 10 + 3 are outside s = (qpos, qvel) of size 12");
}

TEST_F(TaskSpecTest, TheGymSpecsAreFoundByNameAndAnUnknownNameIsRefused) {
  ASSERT_EQ(GymTaskSpecs().size(), 6u);
  for (const TaskSpec& spec : GymTaskSpecs()) EXPECT_EQ(&GymTaskSpec(spec.name), &spec);
  sges_test::ExpectRefused(
      [] { GymTaskSpec("Pendulum-v0"); },
      "GymTaskSpec: unknown task 'Pendulum-v0' (valid: HalfCheetah-v2, Swimmer-v2, Ant-v2, Humanoid-v2, "
      "Hopper-v2, Walker2d-v2)");
}

}  // namespace
}  // namespace sges::mujoco
