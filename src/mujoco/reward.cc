// Reward terms and the centre of mass, with every rounding written out.
//
// Results are reproducible bit for bit only if each product is rounded where the code says. GCC contracts
// a * b + c into one fused multiply-add where the target has one (its default -ffp-contract=fast), and
// which products it fused in the former per-task classes followed from its vectorisation of their
// fixed-size loops. This file is compiled with -ffp-contract=off (src/mujoco/CMakeLists.txt) and fuses
// exactly where those classes were fused under -O3 -march=native, so that runs recorded before the tasks
// became data reproduce: uncapped costs are fused into the running reward, sums of fewer than four squares
// fuse each square, longer ones round each square, and the centre of mass fuses the bodies after the
// last multiple of four. Without an FMA unit nothing is fused, as before.
#include "reward.h"

#include <algorithm>
#include <cmath>

namespace sges::mujoco::internal {
namespace {

// a * b + c, rounded once where the target has an FMA instruction and twice elsewhere.
double MultiplyAdd(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

// The sum of clip(x[i], -clip, clip)^2 in index order.
double SquaredNorm(const double* x, int n, double clip) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = std::clamp(x[i], -clip, clip);
    sum = n < 4 ? MultiplyAdd(v, v, sum) : sum + v * v;
  }
  return sum;
}

// reward - min(weight * squared, max): one rounding for an uncapped cost, else the cost is rounded and
// capped.
double SubtractCost(double reward, const RewardTerm& term, double squared) {
  if (std::isinf(term.max)) return MultiplyAdd(-term.weight, squared, reward);
  return reward - std::min(term.weight * squared, term.max);
}

}  // namespace

double StepReward(const std::vector<RewardTerm>& terms, const StepQuantities& q) {
  double reward = -0.0;  // -0.0 + x == x for every x, +0.0 included.
  for (const RewardTerm& term : terms) {
    switch (term.kind) {
      case RewardTerm::Kind::kForwardVelocity:
        reward = reward + term.weight * (q.x_after - q.x_before) / q.dt;
        break;
      case RewardTerm::Kind::kControlCost:
        reward = SubtractCost(reward, term, SquaredNorm(q.action, q.action_size, term.clip));
        break;
      case RewardTerm::Kind::kContactCost:
        reward = SubtractCost(reward, term, SquaredNorm(q.cfrc_ext, q.cfrc_ext_size, term.clip));
        break;
      case RewardTerm::Kind::kAliveBonus:
        reward = reward + term.weight;
        break;
    }
  }
  return reward;
}

double CenterOfMassX(const mjModel* m, const mjData* d, double total_mass) {
  const int rounded = m->nbody - m->nbody % 4;
  double sum = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    const double mass = m->body_mass[b], x = d->xipos[3 * b];
    sum = b < rounded ? sum + mass * x : MultiplyAdd(mass, x, sum);
  }
  return sum / total_mass;
}

}  // namespace sges::mujoco::internal
