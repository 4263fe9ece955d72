// Observation layouts, and the gym rule that obs and rewards read mjData as the last mj_step left it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mujoco_test_support.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTaskTest;
using testing::MujocoTest;

std::vector<double> Slice(const double* x, int begin, int end) {
  return std::vector<double>(x + begin, x + end);
}

std::vector<double> Clip(std::vector<double> x, double bound) {
  for (double& v : x) v = std::clamp(v, -bound, bound);
  return x;
}

void Append(std::vector<double>& out, const std::vector<double>& part) {
  out.insert(out.end(), part.begin(), part.end());
}

// The reference's observation of each task, assembled independently of the library.
std::vector<double> ExpectedObservation(const std::string& name, const mjModel* m, const mjData* d) {
  std::vector<double> obs;
  const int nb = m->nbody;
  if (name == "HalfCheetah-v2") {
    Append(obs, Slice(d->qpos, 1, 9));
    Append(obs, Slice(d->qvel, 0, 9));
  } else if (name == "Swimmer-v2") {
    Append(obs, Slice(d->qpos, 2, 5));
    Append(obs, Slice(d->qvel, 0, 5));
  } else if (name == "Ant-v2") {
    Append(obs, Slice(d->qpos, 2, 15));
    Append(obs, Slice(d->qvel, 0, 14));
    Append(obs, Clip(Slice(d->cfrc_ext, 0, 6 * nb), 1.0));
  } else if (name == "Humanoid-v2") {
    Append(obs, Slice(d->qpos, 2, 24));
    Append(obs, Slice(d->qvel, 0, 23));
    Append(obs, Slice(d->cinert, 0, 10 * nb));
    Append(obs, Slice(d->cvel, 0, 6 * nb));
    Append(obs, Slice(d->qfrc_actuator, 0, 23));
    Append(obs, Slice(d->cfrc_ext, 0, 6 * nb));
  } else if (name == "Hopper-v2") {
    Append(obs, Slice(d->qpos, 1, 6));
    Append(obs, Clip(Slice(d->qvel, 0, 6), 10.0));
  } else if (name == "Walker2d-v2") {
    Append(obs, Slice(d->qpos, 1, 9));
    Append(obs, Clip(Slice(d->qvel, 0, 9), 10.0));
  }
  return obs;
}

class ObservationTest : public MujocoTaskTest {};

TEST_P(ObservationTest, LayoutIsTheReferences) {
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 21);
  for (int t = 0; t < 8; ++t) {
    env->Step(testing::TestAction(*env, t), obs);
    const std::vector<double> expected = ExpectedObservation(GetParam(), env->model(), env->data());
    ASSERT_EQ(expected.size(), static_cast<std::size_t>(obs.size()));
    EXPECT_EQ(std::vector<double>(obs.data(), obs.data() + obs.size()), expected) << "step " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllTasks, ObservationTest, ::testing::ValuesIn(testing::AllTaskNames()),
                         testing::TaskTestName);

class DerivedFieldsTest : public MujocoTest {};

TEST_F(DerivedFieldsTest, HopperAndWalkerClipVelocitiesToTen) {
  struct Case {
    const char* name;
    int first_qvel;  // Index of qvel[0] in the observation.
  };
  for (const Case& c : {Case{"Hopper-v2", 5}, Case{"Walker2d-v2", 8}}) {
    auto [env, obs] = testing::ResetMujocoEnv(c.name, 21);
    env->mutable_data()->qvel[0] = 50.0;
    env->mutable_data()->qvel[1] = -50.0;
    env->mutable_data()->qvel[2] = 9.5;
    env->Observe(obs);
    EXPECT_EQ(obs[c.first_qvel], 10.0) << c.name;
    EXPECT_EQ(obs[c.first_qvel + 1], -10.0) << c.name;
    EXPECT_EQ(obs[c.first_qvel + 2], 9.5) << c.name;
  }
}

TEST_F(DerivedFieldsTest, CfrcExtStaysZeroSoAntAndHumanoidContactTermsVanish) {
  for (const char* name : {"Ant-v2", "Humanoid-v2"}) {
    auto [env, obs] = testing::ResetMujocoEnv(name, 4);
    int contacts = 0;
    for (int t = 0; t < 60; ++t) {
      env->Step(testing::TestAction(*env, t), obs);
      contacts += env->data()->ncon;
    }
    EXPECT_GT(contacts, 0) << name << ": the body touched the floor";
    const int nb = env->model()->nbody;
    EXPECT_EQ(obs.tail(6 * nb), Eigen::VectorXd::Zero(6 * nb)) << name;
  }
}

TEST_F(DerivedFieldsTest, RungeKuttaTasksReadPositionsOfTheLastStageNotOfTheFinalState) {
  // gym builds obs and rewards without an mj_forward after the step; with RK4, xpos then belongs to
  // the 4th stage. If the library called mj_forward, the two would agree.
  auto [env, obs] = testing::ResetMujocoEnv("Ant-v2", 4);
  for (int t = 0; t < 5; ++t) env->Step(testing::TestAction(*env, t), obs);
  DataPtr copy = MakeData(env->model());
  mj_copyData(copy.get(), env->model(), env->data());
  GuardedForward(env->model(), copy.get());
  EXPECT_NE(copy->xpos[3], env->data()->xpos[3]);
  EXPECT_EQ(std::vector<double>(copy->qpos, copy->qpos + 15), Slice(env->data()->qpos, 0, 15));
}

TEST_F(DerivedFieldsTest, AntsFirstObservationHoldsTheQuaternionAsMujocoLeftIt) {
  // The reset noise hits all four quaternion components; mj_forward (MuJoCo 2.2.2) then normalises
  // the quaternion in qpos, and the first observation reads qpos as it is.
  auto [env, obs] = testing::ResetMujocoEnv("Ant-v2", 8);
  Eigen::VectorXd qpos(15), qvel(14);
  env->DrawResetState(8, qpos, qvel);
  EXPECT_GT(std::abs(qpos.segment<4>(3).norm() - 1.0), 1e-6) << "the drawn quaternion is not unit";
  const Eigen::Vector4d quat = obs.segment<4>(1);  // obs[0] = z, obs[1..4] = quaternion.
  EXPECT_NEAR(quat.norm(), 1.0, 1e-15);
  EXPECT_LT((quat - qpos.segment<4>(3).normalized()).norm(), 1e-15);
}

}  // namespace
}  // namespace sges::mujoco
