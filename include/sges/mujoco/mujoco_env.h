// The common machinery of the Gym v2 MuJoCo tasks (gym 0.15.3 mujoco_env.MujocoEnv).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "sges/core/rng.h"
#include "sges/mujoco/data.h"
#include "sges/mujoco/model.h"
#include "sges/rl/environment.h"

namespace sges::mujoco {

/// The distribution of one reset-noise term: c * U(-1, 1) or c * N(0, 1) per coordinate.
struct ResetNoise {
  /// The family of the draw.
  enum class Kind { kUniform, kNormal };
  Kind qpos_kind = Kind::kUniform;  ///< Noise added to qpos0 (all nq coordinates, quaternions included).
  double qpos_scale = 0.0;          ///< c for qpos: half-width of the uniform or standard deviation.
  Kind qvel_kind = Kind::kUniform;  ///< Noise that becomes qvel (all nv coordinates).
  double qvel_scale = 0.0;          ///< c for qvel.
};

/// The fixed description of one task.
struct TaskSpec {
  std::string name;              ///< Gym id, for example "HalfCheetah-v2".
  int frame_skip = 1;            ///< mj_step calls per environment step.
  int observation_size = 0;      ///< Length of the observation vector.
  int nq = 0;                    ///< Expected model nq (checked at construction).
  int nv = 0;                    ///< Expected model nv.
  int nu = 0;                    ///< Expected model nu (the action size).
  int nbody = 0;                 ///< Expected model nbody (world included).
  ResetNoise noise;              ///< Reset noise.
  int max_episode_steps = 1000;  ///< The TimeLimit of gym's registry.
};

/// What one episode did so far (cleared by Reset).
struct EpisodeStats {
  int steps = 0;                              ///< Environment steps taken.
  double total_reward = 0.0;                  ///< Sum of the step rewards.
  std::array<int, mjNWARNING> warnings = {};  ///< Engine warnings raised in this episode, per mjtWarning.
  bool unstable = false;                      ///< A step was reported unstable.
};

/// A Gym-style MuJoCo task: one mjData per instance over a shared read-only model.
///
/// Step writes the raw action to d->ctrl (MuJoCo clamps it to ctrlrange internally), calls mj_step
/// frame_skip times with no mj_forward afterwards, and builds the observation and reward from mjData
/// as the last mj_step left it (derived quantities such as xpos, cinert and cvel come from the last
/// RK4 stage or, with Euler, from the start of the last substep, as in gym). A step on which the
/// state becomes non-finite or the engine raises a warning (for example mjWARN_BADQACC, after which
/// MuJoCo resets the state by itself) returns unstable = done = true, and so does every later step of
/// the episode; non-finite observation entries of such steps are replaced by 0. An engine error throws Error
/// and the instance needs a Reset.
class MujocoEnv : public rl::Environment {
 public:
  ~MujocoEnv() override = default;

  /// Returns the Gym id of the task.
  std::string name() const override { return spec_.name; }
  /// Returns the length of an observation vector.
  int observation_size() const override { return spec_.observation_size; }
  /// Returns the number of actuators (nu).
  int action_size() const override { return spec_.nu; }
  /// Returns 1000, the TimeLimit of every Gym v2 MuJoCo task. Step does not enforce it.
  int max_episode_steps() const override { return spec_.max_episode_steps; }
  /// Resets the data, sets qpos = qpos0 + noise and qvel = noise from Rng(seed, kEnvReset), calls
  /// mj_forward and writes the first observation.
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  /// Applies the action for frame_skip physics steps and writes the next observation.
  rl::StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                      Eigen::Ref<Eigen::VectorXd> observation) override;

  /// Writes the state Reset(seed) sets before its mj_forward: qpos0 + noise (nq) and noise (nv).
  ///
  /// Note that MuJoCo 2.2.2's mj_forward normalises free-joint quaternions in qpos in place, so after
  /// Reset the quaternion in data()->qpos (and in the first observation) has unit norm.
  void DrawResetState(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> qpos,
                      Eigen::Ref<Eigen::VectorXd> qvel) const;
  /// Returns whether the current state ends the episode by the task's termination rule.
  virtual bool Terminated() const = 0;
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

 protected:
  /// Builds an instance over model; throws std::invalid_argument if its sizes do not match spec or a reset
  /// noise kind is no ResetNoise::Kind.
  MujocoEnv(ModelPtr model, TaskSpec spec);

  /// Returns the coordinate whose change over a step, divided by dt, is the forward-progress reward.
  virtual double ForwardPosition() const = 0;
  /// Returns the reward of the step just simulated from the position before it and the raw action.
  virtual double Reward(double position_before, const double* action) const = 0;
  /// Writes observation_size() values describing the current state.
  virtual void WriteObservation(double* observation) const = 0;

 private:
  void CheckSize(const char* what, Eigen::Index size, int expected) const;

  ModelPtr model_;
  DataPtr data_;
  TaskSpec spec_;
  EpisodeStats stats_;
  bool ready_ = false;  // Reset succeeded and no engine error happened since.
};

}  // namespace sges::mujoco
