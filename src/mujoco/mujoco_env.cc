// MujocoEnv: building a task from its spec, Reset and Step.
#include "sges/mujoco/mujoco_env.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "healthy.h"
#include "observation.h"
#include "reward.h"
#include "sges/mujoco/engine.h"
#include "spec_check.h"

namespace sges::mujoco {
namespace {

double Draw(Rng& rng, ResetNoise::Kind kind, double scale) {
  if (kind == ResetNoise::Kind::kNormal) return scale * rng.Normal();
  return scale * (2.0 * rng.Uniform() - 1.0);
}

bool AllFinite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

}  // namespace

// Copies spec: moving it could happen before LoadModelFile reads spec.model_file.
MujocoEnv::MujocoEnv(TaskSpec spec) : MujocoEnv(LoadModelFile(spec.model_file), spec) {}

MujocoEnv::MujocoEnv(ModelPtr model, TaskSpec spec) : model_(std::move(model)), spec_(std::move(spec)) {
  if (model_ == nullptr) throw std::invalid_argument(spec_.name + ": the model is null");
  const mjModel* m = model_.get();
  internal::CheckTaskSpec(spec_, m);
  observation_size_ = ObservationSize(spec_);
  if (spec_.forward.kind == ForwardCoordinate::Kind::kBodyOrigin) {
    forward_body_ = mj_name2id(m, mjOBJ_BODY, spec_.forward.body.c_str());
  }
  for (int b = 0; b < m->nbody; ++b) total_mass_ += m->body_mass[b];
  data_ = MakeData(m);
}

std::unique_ptr<rl::Environment> MujocoEnv::Clone() const {
  return std::make_unique<MujocoEnv>(model_, spec_);
}

void MujocoEnv::CheckSize(const char* what, Eigen::Index size, int expected) const {
  if (size != expected) {
    throw std::invalid_argument(spec_.name + ": " + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(expected));
  }
}

void MujocoEnv::Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) {
  CheckSize("observation", observation.size(), observation_size_);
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
  internal::WriteObservation(spec_.observation, m, d, observation.data());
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
  CheckSize("observation", observation.size(), observation_size_);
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
  const internal::StepQuantities quantities = {.x_before = position_before,
                                               .x_after = ForwardPosition(),
                                               .dt = dt(),
                                               .action = action.data(),
                                               .action_size = spec_.nu,
                                               .cfrc_ext = d->cfrc_ext,
                                               .cfrc_ext_size = 6 * m->nbody};
  result.reward = internal::StepReward(spec_.reward, quantities);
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
  internal::WriteObservation(spec_.observation, m, d, obs);
  if (result.unstable) {
    for (int i = 0; i < observation_size_; ++i) {
      if (!std::isfinite(obs[i])) obs[i] = 0.0;
    }
    stats_.unstable = true;
  }
  ++stats_.steps;
  stats_.total_reward += result.reward;
  return result;
}

void MujocoEnv::Observe(Eigen::Ref<Eigen::VectorXd> observation) const {
  CheckSize("observation", observation.size(), observation_size_);
  internal::WriteObservation(spec_.observation, model_.get(), data_.get(), observation.data());
}

bool MujocoEnv::Healthy() const { return internal::Healthy(spec_, data_.get()); }

bool MujocoEnv::Terminated() const { return spec_.terminate_when_unhealthy && !Healthy(); }

double MujocoEnv::ForwardPosition() const {
  const ForwardCoordinate& forward = spec_.forward;
  switch (forward.kind) {
    case ForwardCoordinate::Kind::kQpos:
      return data_->qpos[forward.qpos_index];
    case ForwardCoordinate::Kind::kBodyOrigin:
      return data_->xpos[3 * forward_body_];
    case ForwardCoordinate::Kind::kCenterOfMass:
      return internal::CenterOfMassX(model_.get(), data_.get(), total_mass_);
  }
  return 0.0;
}

}  // namespace sges::mujoco
