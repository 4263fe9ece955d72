// The six Gym v2 locomotion tasks as data (gym 0.15.3 half_cheetah.py, swimmer.py, ant.py, humanoid.py,
// hopper.py and walker2d.py).
//
// Every field is documented in sges/mujoco/task_spec.h. In short: model_file and frame_skip give the physics
// (dt = timestep * frame_skip); timestep, nq, nv, nu and nbody are what the model must have; observation
// lists mjData arrays in order, each without its first `skip` entries and clipped; forward is the x whose
// velocity the kForwardVelocity term pays; reward's terms are added in this order (which fixes the last bit
// of the sum); healthy, healthy_needs_finite_state and terminate_when_unhealthy are the termination rule;
// noise gives qpos = qpos0 + noise and qvel = noise, uniform c * U(-1, 1) or normal c * N(0, 1).
#include "sges/mujoco/gym_tasks.h"

#include <stdexcept>

namespace sges::mujoco {
namespace {

using Field = ObservationPart::Field;
using Noise = ResetNoise::Kind;
using Position = ForwardCoordinate::Kind;
using Term = RewardTerm::Kind;

// Observation (17): qpos[1:] (all but rootx), qvel. Reward: dx/dt - 0.1 |a|^2 with x = qpos[0] (rootx).
// Never terminates. Euler 0.01 x 5.
TaskSpec HalfCheetah() {
  return {.name = "HalfCheetah-v2",
          .model_file = "half_cheetah.xml",
          .frame_skip = 5,
          .timestep = 0.01,
          .nq = 9,
          .nv = 9,
          .nu = 6,
          .nbody = 8,
          .observation = {{.field = Field::kQpos, .skip = 1}, {.field = Field::kQvel}},
          .forward = {.kind = Position::kQpos, .qpos_index = 0},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.0},
                     {.kind = Term::kControlCost, .weight = 0.1}},
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.1,
              .qvel_kind = Noise::kNormal,
              .qvel_scale = 0.1,
          }};
}

// Observation (8): qpos[2:] (the joint angles), qvel. Reward: dx/dt - 1e-4 |a|^2 with x = qpos[0].
// Never terminates. RK4 0.01 x 4.
TaskSpec Swimmer() {
  return {.name = "Swimmer-v2",
          .model_file = "swimmer.xml",
          .frame_skip = 4,
          .timestep = 0.01,
          .nq = 5,
          .nv = 5,
          .nu = 2,
          .nbody = 4,
          .observation = {{.field = Field::kQpos, .skip = 2}, {.field = Field::kQvel}},
          .forward = {.kind = Position::kQpos, .qpos_index = 0},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.0},
                     {.kind = Term::kControlCost, .weight = 1e-4}},
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.1,
              .qvel_kind = Noise::kUniform,
              .qvel_scale = 0.1,
          }};
}

// Observation (111): qpos[2:] (z, quaternion, 8 joints), qvel, clip(cfrc_ext, -1, 1). Reward: dx/dt - 0.5
// |a|^2
// - 0.5e-3 |clip(cfrc_ext, -1, 1)|^2 + 1 with x = xpos[torso][0]. Healthy: finite state and 0.2 <= z <= 1.
// RK4 0.01 x 5. The noise also hits the free joint's quaternion (mj_forward normalises it).
TaskSpec Ant() {
  return {.name = "Ant-v2",
          .model_file = "ant.xml",
          .frame_skip = 5,
          .timestep = 0.01,
          .nq = 15,
          .nv = 14,
          .nu = 8,
          .nbody = 14,
          .observation = {{.field = Field::kQpos, .skip = 2},
                          {.field = Field::kQvel},
                          {.field = Field::kCfrcExt, .clip = 1.0}},
          .forward = {.kind = Position::kBodyOrigin, .body = "torso"},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.0},
                     {.kind = Term::kControlCost, .weight = 0.5},
                     {.kind = Term::kContactCost, .weight = 0.5e-3, .clip = 1.0},
                     {.kind = Term::kAliveBonus, .weight = 1.0}},
          .healthy = {{.first = 2, .low = 0.2, .high = 1.0, .closed = true}},
          .healthy_needs_finite_state = true,
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.1,
              .qvel_kind = Noise::kNormal,
              .qvel_scale = 0.1,
          }};
}

// Observation (376): qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext. Reward: 1.25 dc/dt
// - 0.1 |clip(a, -0.4, 0.4)|^2 - min(0.5e-6 |cfrc_ext|^2, 10) + 5 with c the centre of mass's x; the clip
// reproduces MuJoCo < 2.2.1, which clamped d->ctrl to ctrlrange in place. Healthy: 1 <= z <= 2 (no
// finiteness test). RK4 0.003 x 5 (PGS solver).
TaskSpec Humanoid() {
  return {.name = "Humanoid-v2",
          .model_file = "humanoid.xml",
          .frame_skip = 5,
          .timestep = 0.003,
          .nq = 24,
          .nv = 23,
          .nu = 17,
          .nbody = 14,
          .observation = {{.field = Field::kQpos, .skip = 2},
                          {.field = Field::kQvel},
                          {.field = Field::kCinert},
                          {.field = Field::kCvel},
                          {.field = Field::kQfrcActuator},
                          {.field = Field::kCfrcExt}},
          .forward = {.kind = Position::kCenterOfMass},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.25},
                     {.kind = Term::kControlCost, .weight = 0.1, .clip = 0.4},
                     {.kind = Term::kContactCost, .weight = 0.5e-6, .max = 10.0},
                     {.kind = Term::kAliveBonus, .weight = 5.0}},
          .healthy = {{.first = 2, .low = 1.0, .high = 2.0, .closed = true}},
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.01,
              .qvel_kind = Noise::kUniform,
              .qvel_scale = 0.01,
          }};
}

// Observation (11): qpos[1:], clip(qvel, -10, 10). Reward: dx/dt + 1 - 1e-3 |a|^2 with x = qpos[0]. Healthy:
// s = (qpos, qvel) finite, |s[2:]| < 100, height qpos[1] > 0.7 and |angle qpos[2]| < 0.2. RK4 0.002 x 4.
TaskSpec Hopper() {
  return {.name = "Hopper-v2",
          .model_file = "hopper.xml",
          .frame_skip = 4,
          .timestep = 0.002,
          .nq = 6,
          .nv = 6,
          .nu = 3,
          .nbody = 5,
          .observation = {{.field = Field::kQpos, .skip = 1}, {.field = Field::kQvel, .clip = 10.0}},
          .forward = {.kind = Position::kQpos, .qpos_index = 0},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.0},
                     {.kind = Term::kAliveBonus, .weight = 1.0},
                     {.kind = Term::kControlCost, .weight = 1e-3}},
          .healthy = {{.first = 2, .count = 10, .low = -100.0, .high = 100.0},
                      {.first = 1, .low = 0.7},
                      {.first = 2, .low = -0.2, .high = 0.2}},
          .healthy_needs_finite_state = true,
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.005,
              .qvel_kind = Noise::kUniform,
              .qvel_scale = 0.005,
          }};
}

// Observation (17): qpos[1:], clip(qvel, -10, 10). Reward: dx/dt + 1 - 1e-3 |a|^2 with x = qpos[0]. Healthy:
// 0.8 < height qpos[1] < 2 and -1 < angle qpos[2] < 1 (no finiteness test). RK4 0.002 x 4.
TaskSpec Walker2d() {
  return {.name = "Walker2d-v2",
          .model_file = "walker2d.xml",
          .frame_skip = 4,
          .timestep = 0.002,
          .nq = 9,
          .nv = 9,
          .nu = 6,
          .nbody = 8,
          .observation = {{.field = Field::kQpos, .skip = 1}, {.field = Field::kQvel, .clip = 10.0}},
          .forward = {.kind = Position::kQpos, .qpos_index = 0},
          .reward = {{.kind = Term::kForwardVelocity, .weight = 1.0},
                     {.kind = Term::kAliveBonus, .weight = 1.0},
                     {.kind = Term::kControlCost, .weight = 1e-3}},
          .healthy = {{.first = 1, .low = 0.8, .high = 2.0}, {.first = 2, .low = -1.0, .high = 1.0}},
          .noise = {
              .qpos_kind = Noise::kUniform,
              .qpos_scale = 0.005,
              .qvel_kind = Noise::kUniform,
              .qvel_scale = 0.005,
          }};
}

}  // namespace

const std::vector<TaskSpec>& GymTaskSpecs() {
  static const std::vector<TaskSpec> specs = {HalfCheetah(), Swimmer(), Ant(),
                                              Humanoid(),    Hopper(),  Walker2d()};
  return specs;
}

const TaskSpec& GymTaskSpec(const std::string& name) {
  std::string valid;
  for (const TaskSpec& spec : GymTaskSpecs()) {
    if (spec.name == name) return spec;
    valid += (valid.empty() ? "" : ", ") + spec.name;
  }
  throw std::invalid_argument("GymTaskSpec: unknown task '" + name + "' (valid: " + valid + ")");
}

}  // namespace sges::mujoco
