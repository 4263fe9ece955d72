// Reset noise, determinism and Clone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mujoco_test_support.h"
#include "sges/mujoco/gym_tasks.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTaskTest;

// Checks that the noise of n resets has the stated distribution, coordinate by coordinate.
//
// For each coordinate x = qpos - qpos0 (or qvel) the test compares the sample mean with 0 and the
// sample second moment m2 = mean(x^2) with the variance sigma^2 (c^2/3 for U(-c, c), c^2 for c N(0, 1)).
// The tolerances are 5 standard errors: sqrt(sigma^2 / n) for the mean and sqrt((mu4 - sigma^4) / n)
// for m2, with mu4 = c^4/5 (uniform) or 3 c^4 (normal). A correct sampler fails one such check with
// probability about 6e-7, so the ~100 checks per task fail together with probability < 1e-4; a wrong
// scale or family (for example U(-c, c) instead of c N(0, 1): variance off by a factor 3) is off by far
// more than 5 standard errors at n = 4000. The uniform draws must also stay inside [-c, c].
void ExpectNoise(const std::vector<std::vector<double>>& samples, ResetNoise::Kind kind, double c,
                 const char* what) {
  const double n = static_cast<double>(samples.size());
  const int dim = static_cast<int>(samples[0].size());
  const bool uniform = kind == ResetNoise::Kind::kUniform;
  const double var = uniform ? c * c / 3.0 : c * c;
  const double mu4 = uniform ? std::pow(c, 4) / 5.0 : 3.0 * std::pow(c, 4);
  for (int i = 0; i < dim; ++i) {
    double sum = 0.0, sum2 = 0.0, max_abs = 0.0;
    for (const std::vector<double>& s : samples) {
      sum += s[i];
      sum2 += s[i] * s[i];
      max_abs = std::max(max_abs, std::abs(s[i]));
    }
    EXPECT_NEAR(sum / n, 0.0, 5.0 * std::sqrt(var / n)) << what << "[" << i << "] mean";
    EXPECT_NEAR(sum2 / n, var, 5.0 * std::sqrt((mu4 - var * var) / n)) << what << "[" << i << "] variance";
    if (uniform) {
      EXPECT_LE(max_abs, c * (1.0 + 1e-12)) << what << "[" << i << "]";
    } else {
      EXPECT_GT(max_abs, 2.5 * c) << what << "[" << i << "] looks bounded, not normal";
    }
  }
}

class ResetTest : public MujocoTaskTest {};

TEST_P(ResetTest, NoiseHasTheStatedDistributionOnEveryCoordinate) {
  std::unique_ptr<MujocoEnv> env = testing::MakeMujocoEnv(GetParam());
  const mjModel* m = env->model();
  constexpr int kResets = 4000;
  std::vector<std::vector<double>> qpos(kResets, std::vector<double>(m->nq));
  std::vector<std::vector<double>> qvel(kResets, std::vector<double>(m->nv));
  Eigen::VectorXd drawn_qpos(m->nq), drawn_qvel(m->nv);
  for (int r = 0; r < kResets; ++r) {
    env->DrawResetState(1000 + r, drawn_qpos, drawn_qvel);
    for (int i = 0; i < m->nq; ++i) qpos[r][i] = drawn_qpos[i] - m->qpos0[i];
    for (int i = 0; i < m->nv; ++i) qvel[r][i] = drawn_qvel[i];
  }
  const ResetNoise& noise = env->spec().noise;
  ExpectNoise(qpos, noise.qpos_kind, noise.qpos_scale, "qpos");
  ExpectNoise(qvel, noise.qvel_kind, noise.qvel_scale, "qvel");
}

TEST_P(ResetTest, ResetSetsTheDrawnStateAndMujocoNormalisesFreeJointQuaternions) {
  std::unique_ptr<MujocoEnv> env = testing::MakeMujocoEnv(GetParam());
  const mjModel* m = env->model();
  Eigen::VectorXd obs(env->observation_size());
  Eigen::VectorXd qpos(m->nq), qvel(m->nv);
  for (std::uint64_t seed : {0u, 1u, 99u}) {
    env->Reset(seed, obs);
    env->DrawResetState(seed, qpos, qvel);
    EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(env->data()->qvel, m->nv), qvel);
    // MuJoCo 2.2.2's mj_kinematics normalises free-joint quaternions in qpos in place.
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_FREE) continue;
      const int adr = m->jnt_qposadr[j] + 3;
      qpos.segment<4>(adr).normalize();
    }
    const Eigen::Map<const Eigen::VectorXd> actual(env->data()->qpos, m->nq);
    EXPECT_LT((actual - qpos).cwiseAbs().maxCoeff(), 1e-15) << "seed " << seed;
  }
}

TEST_P(ResetTest, NoiseScaleAndFamilyAreTheReferences) {
  struct Noise {
    const char* name;
    ResetNoise::Kind qpos_kind;
    double qpos_scale;
    ResetNoise::Kind qvel_kind;
    double qvel_scale;
  };
  using K = ResetNoise::Kind;
  const Noise table[] = {{"HalfCheetah-v2", K::kUniform, 0.1, K::kNormal, 0.1},
                         {"Swimmer-v2", K::kUniform, 0.1, K::kUniform, 0.1},
                         {"Ant-v2", K::kUniform, 0.1, K::kNormal, 0.1},
                         {"Humanoid-v2", K::kUniform, 0.01, K::kUniform, 0.01},
                         {"Hopper-v2", K::kUniform, 0.005, K::kUniform, 0.005},
                         {"Walker2d-v2", K::kUniform, 0.005, K::kUniform, 0.005}};
  std::unique_ptr<MujocoEnv> env = testing::MakeMujocoEnv(GetParam());
  for (const Noise& n : table) {
    if (GetParam() != n.name) continue;
    EXPECT_EQ(env->spec().noise.qpos_kind, n.qpos_kind);
    EXPECT_EQ(env->spec().noise.qpos_scale, n.qpos_scale);
    EXPECT_EQ(env->spec().noise.qvel_kind, n.qvel_kind);
    EXPECT_EQ(env->spec().noise.qvel_scale, n.qvel_scale);
  }
}

TEST_P(ResetTest, FirstObservationIsBuiltFromTheForwardedResetState) {
  auto [env, obs] = testing::ResetMujocoEnv(GetParam(), 77);
  // Observe reads the same state again, and a second mj_forward finds it consistent.
  Eigen::VectorXd again(env->observation_size());
  env->Observe(again);
  EXPECT_EQ(obs, again);
  // Up to rounding: renormalising an already normalised free-joint quaternion may move its last bit.
  GuardedForward(env->model(), env->mutable_data());
  env->Observe(again);
  EXPECT_LT((obs - again).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_TRUE(obs.allFinite());
  EXPECT_EQ(env->data()->time, 0.0);
}

// One episode: the observations and rewards, compared bitwise.
struct Trace {
  std::vector<double> values;
  bool operator==(const Trace& other) const {
    return values.size() == other.values.size() &&
           std::memcmp(values.data(), other.values.data(), values.size() * sizeof(double)) == 0;
  }
};

Trace RunEpisode(rl::Environment& env, std::uint64_t seed, int steps, std::uint64_t action_key = 0) {
  auto& mj = dynamic_cast<MujocoEnv&>(env);
  Trace trace;
  Eigen::VectorXd obs(env.observation_size());
  env.Reset(seed, obs);
  trace.values.assign(obs.data(), obs.data() + obs.size());
  for (int t = 0; t < steps; ++t) {
    const rl::StepResult r = env.Step(testing::TestAction(mj, action_key + t), obs);
    trace.values.insert(trace.values.end(), obs.data(), obs.data() + obs.size());
    trace.values.push_back(r.reward);
    trace.values.push_back(r.done ? 1.0 : 0.0);
    if (r.done) break;
  }
  return trace;
}

TEST_P(ResetTest, ASeedGivesTheSameEpisodeTwiceBitwise) {
  std::unique_ptr<rl::Environment> a = MakeEnvironment(GetParam());
  std::unique_ptr<rl::Environment> b = MakeEnvironment(GetParam());
  const Trace first = RunEpisode(*a, 42, 200);
  EXPECT_TRUE(first == RunEpisode(*a, 42, 200)) << "same instance, reset again";
  EXPECT_TRUE(first == RunEpisode(*b, 42, 200)) << "another instance";
  RunEpisode(*b, 43, 50);  // Leave b in some other state: Reset must not depend on it.
  EXPECT_TRUE(first == RunEpisode(*b, 42, 200)) << "after another episode";
  EXPECT_FALSE(first == RunEpisode(*a, 43, 200)) << "another seed";
}

TEST_P(ResetTest, CloneIsAnIndependentInstanceOverTheSameModel) {
  std::unique_ptr<MujocoEnv> env = testing::MakeMujocoEnv(GetParam());
  const Trace original = RunEpisode(*env, 9, 30);
  std::unique_ptr<rl::Environment> clone = env->Clone();
  auto& mj_clone = dynamic_cast<MujocoEnv&>(*clone);
  EXPECT_EQ(clone->name(), env->name());
  EXPECT_EQ(mj_clone.model(), env->model()) << "the model is shared";
  EXPECT_NE(mj_clone.data(), env->data()) << "the data is not";
  Eigen::VectorXd obs(env->observation_size());
  EXPECT_THROW(clone->Step(Eigen::VectorXd::Zero(clone->action_size()), obs), std::logic_error)
      << "a clone starts unreset";

  // Stepping the clone leaves the original's state untouched, and both reproduce the same episode.
  const std::vector<double> qpos_before(env->data()->qpos, env->data()->qpos + env->model()->nq);
  const Trace cloned = RunEpisode(*clone, 9, 30);
  EXPECT_TRUE(cloned == original);
  EXPECT_EQ(std::vector<double>(env->data()->qpos, env->data()->qpos + env->model()->nq), qpos_before);
  RunEpisode(*clone, 10, 30, 500);
  EXPECT_TRUE(RunEpisode(*env, 9, 30) == original);
}

INSTANTIATE_TEST_SUITE_P(AllTasks, ResetTest, ::testing::ValuesIn(testing::AllTaskNames()),
                         testing::TaskTestName);

// A kind cast in from an integer would be drawn as uniform noise without saying so.
TEST(ResetNoise, KindOutsideTheEnumIsRefusedNamingTheTaskFieldAndValue) {
  auto message = [](TaskSpec spec) {
    try {
      MujocoEnv env(std::move(spec));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TaskSpec spec = GymTaskSpec("HalfCheetah-v2");
  spec.noise.qpos_kind = static_cast<ResetNoise::Kind>(7);
  EXPECT_EQ(message(spec),
            "HalfCheetah-v2: noise.qpos_kind = 7 is not a ResetNoise::Kind (uniform or normal)");
  spec = GymTaskSpec("HalfCheetah-v2");
  spec.noise.qvel_kind = static_cast<ResetNoise::Kind>(-2);
  EXPECT_EQ(message(spec),
            "HalfCheetah-v2: noise.qvel_kind = -2 is not a ResetNoise::Kind (uniform or normal)");
  EXPECT_EQ(message(GymTaskSpec("HalfCheetah-v2")), "");
}

}  // namespace
}  // namespace sges::mujoco
