#include "sges/rl/rollout.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace sges::rl {
namespace {

// A scripted task: observation (t, 1, seed) at step t, reward = the action's first entry, done after
// `length` steps; step `unstable_at` reports a diverged simulation. Records what the policy did.
class ScriptedEnv final : public Environment {
 public:
  ScriptedEnv(int length, int unstable_at) : length_(length), unstable_at_(unstable_at) {}
  std::string name() const override { return "Scripted"; }
  int observation_size() const override { return 3; }
  int action_size() const override { return 2; }
  int max_episode_steps() const override { return 1000; }
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> obs) override {
    seed_ = static_cast<double>(seed);
    t_ = 0;
    obs << t_, 1.0, seed_;
  }
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::Ref<Eigen::VectorXd> obs) override {
    last_action_ = a;
    ++t_;
    obs << t_, 1.0, seed_;
    const bool unstable = t_ == unstable_at_;
    return StepResult{a(0), t_ >= length_ || unstable, unstable};
  }
  std::unique_ptr<Environment> Clone() const override {
    return std::make_unique<ScriptedEnv>(length_, unstable_at_);
  }
  Eigen::VectorXd last_action_;

 private:
  int length_, unstable_at_;
  int t_ = 0;
  double seed_ = 0.0;
};

// W = [[2, 3, 0], [0, 0, 1]] in row-major order: the first action is 2 t + 3 at step t.
Eigen::VectorXd Policy() {
  Eigen::VectorXd theta(6);
  theta << 2, 3, 0, 0, 0, 1;
  return theta;
}

TEST(RunEpisode, SumsTheRewardsOfALinearPolicyUntilDone) {
  ScriptedEnv env(10, -1);
  RolloutScratch scratch;
  RunningStat seen(3);
  const EpisodeResult r = RunEpisode(env, Policy(), FilterSnapshot::Identity(3), 7, 1000, &seen, &scratch);
  EXPECT_EQ(r.steps, 10);
  // The identity filter divides by 1 + 1e-8; the sum over t = 0..9 of 2 t + 3 is 120.
  EXPECT_NEAR(r.total_return, 120.0 / (1.0 + 1e-8), 1e-12);
  EXPECT_FALSE(r.unstable);
  // Every observation the policy acted on, and no other (the last one, after done, is not used).
  EXPECT_EQ(seen.count(), 10);
  EXPECT_DOUBLE_EQ(seen.mean()(0), 4.5);
  EXPECT_DOUBLE_EQ(seen.mean()(2), 7.0);
  // The second action reads the third input: the reset's seed.
  EXPECT_NEAR(env.last_action_(1), 7.0 / (1.0 + 1e-8), 1e-13);
}

TEST(RunEpisode, StopsAtTheStepLimit) {
  ScriptedEnv env(10, -1);
  RolloutScratch scratch;
  const EpisodeResult r = RunEpisode(env, Policy(), FilterSnapshot::Identity(3), 1, 4, nullptr, &scratch);
  EXPECT_EQ(r.steps, 4);
  EXPECT_NEAR(r.total_return, (2.0 * 6 + 3.0 * 4) / (1.0 + 1e-8), 1e-12);
}

TEST(RunEpisode, ActsOnTheFilteredObservation) {
  ScriptedEnv env(3, -1);
  RolloutScratch scratch;
  FilterSnapshot filter = FilterSnapshot::Identity(3);
  filter.mean << 0.5, 0.0, 0.0;
  filter.std << 2.0, std::numeric_limits<double>::infinity(), 1.0;  // the constant input is dropped
  const EpisodeResult r = RunEpisode(env, Policy(), filter, 1, 1000, nullptr, &scratch);
  // First action 2 (t - 0.5) / (2 + 1e-8) at t = 0, 1, 2; the second input contributes nothing.
  EXPECT_NEAR(r.total_return, 2.0 * 1.5 / (2.0 + 1e-8), 1e-12);
  EXPECT_EQ(r.steps, 3);
}

TEST(RunEpisode, ReportsADivergedSimulation) {
  ScriptedEnv env(10, 3);
  RolloutScratch scratch;
  const EpisodeResult r = RunEpisode(env, Policy(), FilterSnapshot::Identity(3), 1, 1000, nullptr, &scratch);
  EXPECT_TRUE(r.unstable);
  EXPECT_EQ(r.steps, 3);
}

// Observation (t, 1) at step t, except NaN at step nan_at (0: the reset), which the task does not flag.
class NanObservationEnv final : public Environment {
 public:
  explicit NanObservationEnv(int nan_at) : nan_at_(nan_at) {}
  std::string name() const override { return "NanObservation"; }
  int observation_size() const override { return 2; }
  int action_size() const override { return 1; }
  int max_episode_steps() const override { return 1000; }
  void Reset(std::uint64_t, Eigen::Ref<Eigen::VectorXd> obs) override {
    t_ = 0;
    Observe(obs);
  }
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> obs) override {
    ++t_;
    Observe(obs);
    return StepResult{1.0, false, false};
  }
  std::unique_ptr<Environment> Clone() const override { return std::make_unique<NanObservationEnv>(nan_at_); }

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
    obs << (t_ == nan_at_ ? std::numeric_limits<double>::quiet_NaN() : t_), 1.0;
  }
  int nan_at_;
  int t_ = 0;
};

TEST(RunEpisode, ANonFiniteObservationEndsTheEpisodeAsUnstableBeforeAnyoneSeesIt) {
  NanObservationEnv env(4);
  RolloutScratch scratch;
  RunningStat observed(2);
  const EpisodeResult r =
      RunEpisode(env, Eigen::VectorXd::Zero(2), FilterSnapshot::Identity(2), 1, 1000, &observed, &scratch);
  EXPECT_TRUE(r.unstable);
  EXPECT_EQ(r.steps, 4);
  EXPECT_EQ(observed.count(), 4);  // the observations of steps 0 to 3, all finite
  EXPECT_TRUE(observed.mean().allFinite());
  EXPECT_DOUBLE_EQ(observed.mean()[0], 1.5);
}

TEST(RunEpisode, ANonFiniteFirstObservationIsAnError) {
  NanObservationEnv env(0);
  RolloutScratch scratch;
  try {
    RunEpisode(env, Eigen::VectorXd::Zero(2), FilterSnapshot::Identity(2), 7, 1000, nullptr, &scratch);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "NanObservation: Reset(seed = 7) wrote a non-finite observation");
  }
}

TEST(RunEpisode, RejectsAPolicyOfTheWrongSize) {
  ScriptedEnv env(10, -1);
  RolloutScratch scratch;
  try {
    RunEpisode(env, Eigen::VectorXd::Zero(5), FilterSnapshot::Identity(3), 1, 10, nullptr, &scratch);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 parameters, Scripted needs 6"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sges::rl
