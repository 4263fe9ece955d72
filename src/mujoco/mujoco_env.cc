// The shared Reset/Step machinery of the Gym v2 MuJoCo tasks.
#include "sges/mujoco/mujoco_env.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "sges/mujoco/engine.h"

namespace sges::mujoco {
namespace {

double Draw(Rng& rng, ResetNoise::Kind kind, double scale) {
  if (kind == ResetNoise::Kind::kNormal) return scale * rng.Normal();
  return scale * (2.0 * rng.Uniform() - 1.0);
}

// Throws std::invalid_argument naming the task, the field and the value unless kind is a ResetNoise::Kind.
void CheckKind(const std::string& task, const char* field, ResetNoise::Kind kind) {
  if (kind != ResetNoise::Kind::kUniform && kind != ResetNoise::Kind::kNormal) {
    throw std::invalid_argument(task + ": " + field + " = " + std::to_string(static_cast<int>(kind)) +
                                " is not a ResetNoise::Kind (uniform or normal)");
  }
}

bool AllFinite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

}  // namespace

MujocoEnv::MujocoEnv(ModelPtr model, TaskSpec spec) : model_(std::move(model)), spec_(std::move(spec)) {
  if (model_ == nullptr) throw std::invalid_argument(spec_.name + ": the model is null");
  CheckKind(spec_.name, "noise.qpos_kind", spec_.noise.qpos_kind);
  CheckKind(spec_.name, "noise.qvel_kind", spec_.noise.qvel_kind);
  const mjModel* m = model_.get();
  if (m->nq != spec_.nq || m->nv != spec_.nv || m->nu != spec_.nu || m->nbody != spec_.nbody) {
    throw std::invalid_argument(spec_.name + " needs a model with nq=" + std::to_string(spec_.nq) +
                                " nv=" + std::to_string(spec_.nv) + " nu=" + std::to_string(spec_.nu) +
                                " nbody=" + std::to_string(spec_.nbody) +
                                ", got nq=" + std::to_string(m->nq) + " nv=" + std::to_string(m->nv) +
                                " nu=" + std::to_string(m->nu) + " nbody=" + std::to_string(m->nbody));
  }
  data_ = MakeData(m);
}

void MujocoEnv::CheckSize(const char* what, Eigen::Index size, int expected) const {
  if (size != expected) {
    throw std::invalid_argument(spec_.name + ": " + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(expected));
  }
}

void MujocoEnv::Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) {
  CheckSize("observation", observation.size(), spec_.observation_size);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  ready_ = false;
  GuardedResetData(m, d);
  DrawResetState(seed, Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq),
                 Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv));
  GuardedForward(m, d);
  stats_ = EpisodeStats{};
  // Counters were cleared by mj_resetData: anything now set was raised by the reset's mj_forward.
  for (int w = 0; w < mjNWARNING; ++w) stats_.warnings[w] = d->warning[w].number;
  ready_ = true;
  WriteObservation(observation.data());
}

void MujocoEnv::DrawResetState(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> qpos,
                               Eigen::Ref<Eigen::VectorXd> qvel) const {
  const mjModel* m = model_.get();
  CheckSize("qpos", qpos.size(), m->nq);
  CheckSize("qvel", qvel.size(), m->nv);
  Rng rng(seed, RngDomain::kEnvReset);
  const ResetNoise& noise = spec_.noise;
  // gym's reset_model draws all qpos noise, then all qvel noise; quaternions get noise like the rest.
  for (int i = 0; i < m->nq; ++i) qpos[i] = m->qpos0[i] + Draw(rng, noise.qpos_kind, noise.qpos_scale);
  for (int i = 0; i < m->nv; ++i) qvel[i] = Draw(rng, noise.qvel_kind, noise.qvel_scale);
}

rl::StepResult MujocoEnv::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                               Eigen::Ref<Eigen::VectorXd> observation) {
  CheckSize("action", action.size(), spec_.nu);
  CheckSize("observation", observation.size(), spec_.observation_size);
  if (!ready_) throw std::logic_error(spec_.name + ": Step called before Reset (or after an engine error)");
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < spec_.nu; ++i) d->ctrl[i] = action[i];  // Raw: MuJoCo clamps to ctrlrange itself.
  const double position_before = ForwardPosition();
  int warnings_before[mjNWARNING];
  for (int w = 0; w < mjNWARNING; ++w) warnings_before[w] = d->warning[w].number;

  try {
    GuardedStep(m, d, spec_.frame_skip);
  } catch (...) {
    ready_ = false;
    throw;
  }

  rl::StepResult result;
  result.reward = Reward(position_before, action.data());
  bool warned = false;
  for (int w = 0; w < mjNWARNING; ++w) {
    const int after = d->warning[w].number;
    if (after != warnings_before[w]) {
      warned = true;
      // MuJoCo's automatic reset (bad qpos/qvel/qacc) clears the counters before counting again.
      stats_.warnings[w] += after > warnings_before[w] ? after - warnings_before[w] : after;
    }
  }
  // Sticky until Reset: after MuJoCo's automatic reset the episode is meaningless, and a repeated
  // warning of the same type can leave the counter unchanged (cleared, then counted again).
  result.unstable = stats_.unstable || warned || !AllFinite(d->qpos, m->nq) || !AllFinite(d->qvel, m->nv) ||
                    !std::isfinite(result.reward);
  result.done = result.unstable || Terminated();

  double* obs = observation.data();
  WriteObservation(obs);
  if (result.unstable) {
    for (int i = 0; i < spec_.observation_size; ++i) {
      if (!std::isfinite(obs[i])) obs[i] = 0.0;
    }
    stats_.unstable = true;
  }
  ++stats_.steps;
  stats_.total_reward += result.reward;
  return result;
}

void MujocoEnv::Observe(Eigen::Ref<Eigen::VectorXd> observation) const {
  CheckSize("observation", observation.size(), spec_.observation_size);
  WriteObservation(observation.data());
}

}  // namespace sges::mujoco
