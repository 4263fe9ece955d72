// The one Gym-style MuJoCo task class: it runs any TaskSpec (gym 0.15.3 mujoco_env.MujocoEnv and its tasks).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "sges/core/rng.h"
#include "sges/mujoco/data.h"
#include "sges/mujoco/model.h"
#include "sges/mujoco/task_spec.h"
#include "sges/rl/environment.h"

namespace sges::mujoco {

/// What one episode did so far (cleared by Reset).
struct EpisodeStats {
  int steps = 0;                              ///< Environment steps taken.
  double total_reward = 0.0;                  ///< Sum of the step rewards.
  std::array<int, mjNWARNING> warnings = {};  ///< Engine warnings raised in this episode, per mjtWarning.
  bool unstable = false;                      ///< A step was reported unstable.
};

/// A Gym-style MuJoCo task described by a TaskSpec: one mjData per instance over a shared read-only model.
///
/// Step writes the raw action to d->ctrl (MuJoCo clamps it to ctrlrange internally), calls mj_step
/// frame_skip times with no mj_forward afterwards, and builds the observation and reward from mjData
/// as the last mj_step left it (derived quantities such as xpos, cinert and cvel come from the last
/// RK4 stage or, with Euler, from the start of the last substep, as in gym). A step on which the
/// state becomes non-finite or the engine raises a warning (for example mjWARN_BADQACC, after which
/// MuJoCo resets the state by itself) returns unstable = done = true, and so does every later step of
/// the episode; non-finite observation entries of such steps are replaced by 0. An engine error throws Error
/// and the instance needs a Reset.
class MujocoEnv final : public rl::Environment {
 public:
  /// Loads spec.model_file (one compiled model per path in the process) and builds the task over it.
  explicit MujocoEnv(TaskSpec spec);
  /// Builds the task over model; throws std::invalid_argument if the model does not fit spec or spec is
  /// invalid.
  MujocoEnv(ModelPtr model, TaskSpec spec);
  ~MujocoEnv() override = default;

  /// Returns the Gym id of the task.
  std::string name() const override { return spec_.name; }
  /// Returns the length of an observation vector.
  int observation_size() const override { return observation_size_; }
  /// Returns the number of actuators (nu).
  int action_size() const override { return spec_.nu; }
  /// Returns the spec's step limit (1000 for every Gym v2 MuJoCo task). Step does not enforce it.
  int max_episode_steps() const override { return spec_.max_episode_steps; }
  /// Resets the data, sets qpos = qpos0 + noise and qvel = noise from Rng(seed, kEnvReset), calls
  /// mj_forward and writes the first observation.
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  /// Applies the action for frame_skip physics steps and writes the next observation.
  rl::StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                      Eigen::Ref<Eigen::VectorXd> observation) override;
  /// Returns a fresh instance sharing this one's model (it needs a Reset before stepping).
  std::unique_ptr<rl::Environment> Clone() const override;

  /// Writes the state Reset(seed) sets before its mj_forward: qpos0 + noise (nq) and noise (nv).
  ///
  /// Note that MuJoCo 2.2.2's mj_forward normalises free-joint quaternions in qpos in place, so after
  /// Reset the quaternion in data()->qpos (and in the first observation) has unit norm.
  void DrawResetState(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> qpos,
                      Eigen::Ref<Eigen::VectorXd> qvel) const;
  /// Returns whether the current state is healthy by the spec's ranges (and finiteness test).
  bool Healthy() const;
  /// Returns whether the current state ends the episode: unhealthy, if the spec terminates then.
  bool Terminated() const;
  /// Writes the observation of the current state (as Step would) without stepping.
  void Observe(Eigen::Ref<Eigen::VectorXd> observation) const;

  /// Returns the task's fixed description.
  const TaskSpec& spec() const { return spec_; }
  /// Returns the physics steps per environment step.
  int frame_skip() const { return spec_.frame_skip; }
  /// Returns the duration of one environment step, timestep * frame_skip.
  double dt() const { return model_->opt.timestep * spec_.frame_skip; }
  /// Returns the shared model.
  const mjModel* model() const { return model_.get(); }
  /// Returns the shared model's owner, to build more instances over it.
  const ModelPtr& shared_model() const { return model_; }
  /// Returns the simulation state.
  const mjData* data() const { return data_.get(); }
  /// Returns the simulation state for tests and tools that set it directly.
  mjData* mutable_data() { return data_.get(); }
  /// Returns the statistics of the current episode.
  const EpisodeStats& episode_stats() const { return stats_; }

 private:
  void CheckSize(const char* what, Eigen::Index size, int expected) const;
  // The x of the forward-velocity reward in the current state.
  double ForwardPosition() const;

  ModelPtr model_;
  DataPtr data_;
  TaskSpec spec_;
  int observation_size_ = 0;
  int forward_body_ = -1;    // The body of a kBodyOrigin forward coordinate.
  double total_mass_ = 0.0;  // Sum of body_mass, world included (for kCenterOfMass).
  EpisodeStats stats_;
  bool ready_ = false;  // Reset succeeded and no engine error happened since.
};

}  // namespace sges::mujoco
