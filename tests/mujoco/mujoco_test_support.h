// Shared fixtures and helpers of the sges::mujoco tests.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sges/core/rng.h"
#include "sges/mujoco/engine.h"
#include "sges/mujoco/environments.h"
#include "sges/mujoco/mujoco_env.h"

namespace sges::mujoco::testing {

/// The six Gym ids, for parameterised tests.
inline std::vector<std::string> AllTaskNames() {
  std::vector<std::string> names;
  for (const EnvironmentInfo& info : ListEnvironments()) names.push_back(info.name);
  return names;
}

/// Turns "HalfCheetah-v2" into "HalfCheetah_v2" for test names.
inline std::string TaskTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

/// Builds a task by id as a MujocoEnv.
inline std::unique_ptr<MujocoEnv> MakeMujocoEnv(const std::string& name) {
  std::unique_ptr<rl::Environment> env = MakeEnvironment(name);
  auto* raw = dynamic_cast<MujocoEnv*>(env.get());
  if (raw == nullptr) return nullptr;
  env.release();
  return std::unique_ptr<MujocoEnv>(raw);
}

/// A task's environment and an observation of its size, as ResetMujocoEnv returns them.
struct EnvAndObservation {
  std::unique_ptr<MujocoEnv> env;  ///< The task.
  Eigen::VectorXd obs;             ///< Its observation after the reset.
};

/// Builds a task by id as a MujocoEnv and resets it with seed.
inline EnvAndObservation ResetMujocoEnv(const std::string& name, std::uint64_t seed) {
  EnvAndObservation e{MakeMujocoEnv(name), Eigen::VectorXd()};
  e.obs.resize(e.env->observation_size());
  e.env->Reset(seed, e.obs);
  return e;
}

/// A deterministic action in the task's ctrlrange scaled by `scale` (values outside when scale > 1).
inline Eigen::VectorXd TestAction(const MujocoEnv& env, std::uint64_t step, double scale = 1.0) {
  Rng rng(1234, RngDomain::kUser, step);
  Eigen::VectorXd a(env.action_size());
  for (int i = 0; i < a.size(); ++i) {
    const double hi = env.model()->actuator_ctrlrange[2 * i + 1];
    a[i] = scale * hi * (2.0 * rng.Uniform() - 1.0);
  }
  return a;
}

/// Fails the test if MuJoCo raised any warning on this thread while it ran.
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override { warnings_at_start_ = ThreadWarningCount(); }
  void TearDown() override {
    if (!expect_warnings_) {
      EXPECT_EQ(ThreadWarningCount(), warnings_at_start_) << "MuJoCo warning: " << ThreadLastWarning();
    }
  }
  /// Declares that this test provokes MuJoCo warnings on purpose.
  void AllowWarnings() { expect_warnings_ = true; }
  /// Returns how many warnings were raised since the test started.
  std::uint64_t WarningsSinceStart() const { return ThreadWarningCount() - warnings_at_start_; }

 private:
  std::uint64_t warnings_at_start_ = 0;
  bool expect_warnings_ = false;
};

/// MujocoTest parameterised by a Gym id.
class MujocoTaskTest : public MujocoTest, public ::testing::WithParamInterface<std::string> {};

}  // namespace sges::mujoco::testing
