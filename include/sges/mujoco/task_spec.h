// The data that describes a Gym-style MuJoCo task: model, observation, reward, health and reset noise.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace sges::mujoco {

/// No limit: the default of every clip, cap and range bound below.
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// The distribution of one reset-noise term: c * U(-1, 1) or c * N(0, 1) per coordinate.
struct ResetNoise {
  /// The family of the draw.
  enum class Kind { kUniform, kNormal };
  Kind qpos_kind = Kind::kUniform;  ///< Noise added to qpos0 (all nq coordinates, quaternions included).
  double qpos_scale = 0.0;          ///< c for qpos: half-width of the uniform or standard deviation.
  Kind qvel_kind = Kind::kUniform;  ///< Noise that becomes qvel (all nv coordinates).
  double qvel_scale = 0.0;          ///< c for qvel.
};

/// One block of the observation: an mjData array from entry `skip` to its end, each value clipped.
struct ObservationPart {
  /// The mjData arrays an observation reads, with their lengths.
  enum class Field {
    kQpos,          ///< qpos (nq).
    kQvel,          ///< qvel (nv).
    kCinert,        ///< cinert (10 per body, world included).
    kCvel,          ///< cvel (6 per body).
    kQfrcActuator,  ///< qfrc_actuator (nv).
    kCfrcExt,       ///< cfrc_ext (6 per body; never computed by Step, so 0).
  };
  Field field = Field::kQpos;  ///< The array read.
  int skip = 0;                ///< Leading entries left out (gym leaves out the root's x, or x and y).
  double clip = kUnbounded;    ///< Each value is clipped to [-clip, clip].
};

/// The x coordinate whose change over a step, divided by dt, the forward-velocity reward pays.
struct ForwardCoordinate {
  /// Where the coordinate is read (after the last mj_step of a step, as gym reads it).
  enum class Kind {
    kQpos,          ///< qpos[qpos_index], for example the root's x slide joint.
    kBodyOrigin,    ///< xpos[body][0], the body frame's origin (gym's get_body_com), not its centre of mass.
    kCenterOfMass,  ///< The body_mass-weighted mean of xipos[:, 0] over all bodies (gym's mass_center).
  };
  Kind kind = Kind::kQpos;  ///< Where the coordinate is read.
  int qpos_index = 0;       ///< With kQpos: the qpos entry.
  std::string body = {};    ///< With kBodyOrigin: the body's name in the model.
};

/// One term of the step reward; TaskSpec::reward adds its terms in order.
///
/// A cost term subtracts weight * |clip(v)|^2, where v is the raw action (kControlCost) or cfrc_ext
/// (kContactCost), each entry clipped to [-clip, clip]; with a finite max the cost is first capped at max.
struct RewardTerm {
  /// What the term measures.
  enum class Kind {
    kForwardVelocity,  ///< + weight * (x_after - x_before) / dt, x as TaskSpec::forward says.
    kControlCost,      ///< - weight * |clip(action)|^2 (the action as Step received it).
    kContactCost,      ///< - min(weight * |clip(cfrc_ext)|^2, max).
    kAliveBonus,       ///< + weight on every step, healthy or not (gym v2's alive bonus).
  };
  Kind kind = Kind::kAliveBonus;  ///< What the term measures.
  double weight = 0.0;            ///< Its weight (positive for a cost: the cost is subtracted).
  double clip = kUnbounded;       ///< Costs: each entry is clipped to [-clip, clip] before squaring.
  double max = kUnbounded;        ///< Costs: the largest cost charged.
};

/// A range that entries first .. first + count - 1 of the state s = (qpos, qvel) must each lie in.
///
/// The tests are gym v2's: an open range is `low < x < high`, so NaN fails it; a closed one is
/// `not (x < low or x > high)`, so NaN passes it (TaskSpec::healthy_needs_finite_state rejects NaN).
struct HealthyRange {
  int first = 0;             ///< Index in s (gym's state_vector()): qpos[i] is s[i], qvel[i] is s[nq + i].
  int count = 1;             ///< Number of consecutive entries tested.
  double low = -kUnbounded;  ///< Lower bound.
  double high = kUnbounded;  ///< Upper bound.
  bool closed = false;       ///< Whether the bounds themselves are healthy.
};

/// The fixed description of one task; MujocoEnv runs it.
struct TaskSpec {
  std::string name = {};        ///< Gym id, for example "HalfCheetah-v2".
  std::string model_file = {};  ///< MJCF file for FindModelFile (a path if it contains a '/').
  int frame_skip = 1;           ///< mj_step calls per environment step.
  double timestep = 0.0;        ///< Expected model opt.timestep in seconds (checked at construction).
  int nq = 0;                   ///< Expected model nq (checked at construction).
  int nv = 0;                   ///< Expected model nv.
  int nu = 0;                   ///< Expected model nu (the action size).
  int nbody = 0;                ///< Expected model nbody (world included).
  std::vector<ObservationPart> observation = {};  ///< The observation: these parts, concatenated in order.
  ForwardCoordinate forward = {};                 ///< The x of the forward-velocity reward.
  std::vector<RewardTerm> reward = {};            ///< The step reward: these terms, added in this order.
  std::vector<HealthyRange> healthy = {};         ///< The state is healthy when it lies in every range.
  bool healthy_needs_finite_state = false;        ///< Healthy also needs every qpos and qvel entry finite.
  bool terminate_when_unhealthy = true;           ///< An unhealthy state ends the episode (done).
  ResetNoise noise = {};                          ///< Reset noise.
  int max_episode_steps = 1000;                   ///< gym's TimeLimit (Step does not enforce it).
};

/// Returns the length of spec's observation, from its parts and its nq, nv and nbody.
int ObservationSize(const TaskSpec& spec);

}  // namespace sges::mujoco
