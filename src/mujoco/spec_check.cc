// What a TaskSpec must satisfy to run on a model: known enumerators, the model's sizes, indices in range.
#include "spec_check.h"

#include <stdexcept>
#include <string>

#include "observation.h"

namespace sges::mujoco::internal {
namespace {

// Throws std::invalid_argument naming the task, the field and the value unless kind is a ResetNoise::Kind.
void CheckKind(const std::string& task, const char* field, ResetNoise::Kind kind) {
  if (kind != ResetNoise::Kind::kUniform && kind != ResetNoise::Kind::kNormal) {
    throw std::invalid_argument(task + ": " + field + " = " + std::to_string(static_cast<int>(kind)) +
                                " is not a ResetNoise::Kind (uniform or normal)");
  }
}

bool IsKind(ForwardCoordinate::Kind kind) {
  using Kind = ForwardCoordinate::Kind;
  return kind == Kind::kQpos || kind == Kind::kBodyOrigin || kind == Kind::kCenterOfMass;
}

bool IsKind(RewardTerm::Kind kind) {
  using Kind = RewardTerm::Kind;
  return kind == Kind::kForwardVelocity || kind == Kind::kControlCost || kind == Kind::kContactCost ||
         kind == Kind::kAliveBonus;
}

// Throws std::invalid_argument with "<task>: <field>[<index>]<what>" unless ok.
void Require(bool ok, const TaskSpec& spec, const char* field, std::size_t index, const std::string& what) {
  if (!ok) throw std::invalid_argument(spec.name + ": " + field + "[" + std::to_string(index) + "]" + what);
}

}  // namespace

void CheckTaskSpec(const TaskSpec& spec, const mjModel* m) {
  CheckKind(spec.name, "noise.qpos_kind", spec.noise.qpos_kind);
  CheckKind(spec.name, "noise.qvel_kind", spec.noise.qvel_kind);
  if (m->nq != spec.nq || m->nv != spec.nv || m->nu != spec.nu || m->nbody != spec.nbody) {
    throw std::invalid_argument(spec.name + " needs a model with nq=" + std::to_string(spec.nq) +
                                " nv=" + std::to_string(spec.nv) + " nu=" + std::to_string(spec.nu) +
                                " nbody=" + std::to_string(spec.nbody) + ", got nq=" + std::to_string(m->nq) +
                                " nv=" + std::to_string(m->nv) + " nu=" + std::to_string(m->nu) +
                                " nbody=" + std::to_string(m->nbody));
  }
  if (m->opt.timestep != spec.timestep) {
    throw std::invalid_argument(spec.name + " needs a model with timestep=" + std::to_string(spec.timestep) +
                                ", got " + std::to_string(m->opt.timestep));
  }
  if (spec.frame_skip < 1) throw std::invalid_argument(spec.name + ": frame_skip must be at least 1");
  for (std::size_t i = 0; i < spec.observation.size(); ++i) {
    const ObservationPart& part = spec.observation[i];
    Require(IsField(part.field), spec, "observation", i,
            ".field = " + std::to_string(static_cast<int>(part.field)) + " is not an ObservationPart::Field");
    const int size = FieldSize(part.field, m->nq, m->nv, m->nbody);
    Require(part.skip >= 0 && part.skip <= size, spec, "observation", i,
            ".skip = " + std::to_string(part.skip) + " is outside [0, " + std::to_string(size) + "]");
  }
  const ForwardCoordinate& forward = spec.forward;
  if (!IsKind(forward.kind)) {
    throw std::invalid_argument(spec.name +
                                ": forward.kind = " + std::to_string(static_cast<int>(forward.kind)) +
                                " is not a ForwardCoordinate::Kind");
  }
  if (forward.kind == ForwardCoordinate::Kind::kQpos &&
      (forward.qpos_index < 0 || forward.qpos_index >= m->nq)) {
    throw std::invalid_argument(spec.name + ": forward.qpos_index = " + std::to_string(forward.qpos_index) +
                                " is outside [0, nq = " + std::to_string(m->nq) + ")");
  }
  if (forward.kind == ForwardCoordinate::Kind::kBodyOrigin &&
      mj_name2id(m, mjOBJ_BODY, forward.body.c_str()) < 0) {
    throw std::invalid_argument(spec.name + ": forward.body '" + forward.body + "' is no body of the model");
  }
  for (std::size_t i = 0; i < spec.reward.size(); ++i) {
    Require(
        IsKind(spec.reward[i].kind), spec, "reward", i,
        ".kind = " + std::to_string(static_cast<int>(spec.reward[i].kind)) + " is not a RewardTerm::Kind");
  }
  const int state_size = m->nq + m->nv;
  for (std::size_t i = 0; i < spec.healthy.size(); ++i) {
    const HealthyRange& range = spec.healthy[i];
    Require(range.first >= 0 && range.count >= 0 && range.first + range.count <= state_size, spec, "healthy",
            i,
            ": entries " + std::to_string(range.first) + " + " + std::to_string(range.count) +
                " are outside s = (qpos, qvel) of size " + std::to_string(state_size));
  }
}

}  // namespace sges::mujoco::internal
