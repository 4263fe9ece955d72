#include "sges/es/step_rule.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "core/enum_names.h"
#include "core/validation.h"
#include "sges/core/binary_exponent.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges {

namespace {
const internal::EnumNames<StepKind> kStepKinds{
    "StepKind", {{StepKind::kSgd, "sgd"}, {StepKind::kMomentum, "momentum"}, {StepKind::kAdam, "adam"}}};
}  // namespace

std::string ToString(StepKind kind) { return kStepKinds.Name(kind); }

StepKind StepKindFromString(const std::string& text) { return kStepKinds.Parse(text, "step"); }

const OptionsDescription<StepOptions>& StepOptions::Description() {
  using O = StepOptions;
  static const auto d =
      OptionsDescription<O>("StepOptions")
          .AddChoice(&O::kind, "kind", "step", "Step rule: sgd, momentum or adam", kStepKinds.type,
                     kStepKinds.values)
          .Add(&O::learning_rate, "learning_rate", "lr", "Learning rate eta", NumberRange::Above(0))
          .Add(&O::momentum, "momentum", "momentum", "Momentum beta of --step momentum",
               NumberRange::RightOpen(0, 1))
          .Add(&O::beta1, "beta1", "adam-beta1", "Adam's first-moment decay", NumberRange::RightOpen(0, 1))
          .Add(&O::beta2, "beta2", "adam-beta2", "Adam's second-moment decay", NumberRange::RightOpen(0, 1))
          .Add(&O::epsilon, "epsilon", "adam-epsilon", "Adam's denominator guard", NumberRange::Above(0))
          .Add(&O::weight_decay, "weight_decay", "weight-decay",
               "L2 weight decay c: the step rule follows g + c x (OpenAI-ES; 0: none)",
               NumberRange::AtLeast(0));
  return d;
}

bool StepOptions::IsValid(Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  return true;
}

StepRule::StepRule(int n, const StepOptions& options)
    : options_(internal::Validated("StepOptions", options)) {
  if (options.kind != StepKind::kSgd) m_ = Eigen::VectorXd::Zero(n);
  if (options.kind == StepKind::kAdam) v_ = Eigen::VectorXd::Zero(n);
}

void StepRule::Apply(const Eigen::Ref<const Eigen::VectorXd>& estimate, Eigen::Ref<Eigen::VectorXd> x) {
  if (options_.weight_decay > 0.0) {
    decayed_ = estimate + options_.weight_decay * x;
    Step(decayed_, x);
  } else {
    Step(estimate, x);
  }
}

void StepRule::Step(const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> x) {
  const double lr = options_.learning_rate;
  ++steps_;
  switch (options_.kind) {
    case StepKind::kSgd:
      x.noalias() -= lr * g;
      break;
    case StepKind::kMomentum:
      m_ = options_.momentum * m_ + (1.0 - options_.momentum) * g;
      x.noalias() -= lr * m_;
      break;
    case StepKind::kAdam: {
      const double b1 = options_.beta1, b2 = options_.beta2;
      m_ = b1 * m_ + (1.0 - b1) * g;
      RescaleSecondMoment(g);
      const double c1 = 1.0 - std::pow(b1, static_cast<double>(steps_));
      const double c2 = 1.0 - std::pow(b2, static_cast<double>(steps_));
      if (v_exponent_ == 0) {
        v_ = b2 * v_ + (1.0 - b2) * g.cwiseProduct(g);
        x.array() -= lr * (m_.array() / c1) / ((v_.array() / c2).sqrt() + options_.epsilon);
      } else {
        // The same with g times 2^-e in the square and the root times 2^e: powers of two, so exact but for
        // entries that underflow, which are negligible beside the largest (about 2^-1000 times it).
        const double down = std::ldexp(1.0, -v_exponent_), up = std::ldexp(1.0, v_exponent_);
        v_ = b2 * v_ + (1.0 - b2) * (down * g).cwiseAbs2();
        x.array() -= lr * (m_.array() / c1) / ((v_.array() / c2).sqrt() * up + options_.epsilon);
      }
      break;
    }
  }
}

namespace {
// Estimates whose largest entry is below 2^kAdamLargestExponent square to below 2^1000, and 1 - beta2 times
// that plus beta2 times v stays finite: the second moment is kept unscaled up to there.
constexpr int kAdamLargestExponent = 500;
// Once scaled, the scale follows the larger of |g| and sqrt(v), kept below 2^(kAdamLargestExponent -
// kAdamScaleSlack) times it, and is lowered only once it is kAdamScaleSlack binary orders too large (so that
// it does not change from one step to the next), or when it can be 0.
constexpr int kAdamScaleSlack = 100;
}  // namespace

void StepRule::RescaleSecondMoment(const Eigen::Ref<const Eigen::VectorXd>& g) {
  const int g_exponent = LargestEntryExponent(g);
  const bool g_large = g_exponent != kZeroVectorExponent && g_exponent > kAdamLargestExponent;
  if (v_exponent_ == 0 && !g_large) return;  // the ordinary case: nothing scaled, bit for bit as before
  // The exponent of the largest of |g| and sqrt(v) in true units; the scale wanted keeps it near 2^400.
  const int v_scaled = LargestEntryExponent(v_);
  int largest = g_exponent == kZeroVectorExponent ? kMinBinaryExponent : g_exponent;
  if (v_scaled != kZeroVectorExponent) largest = std::max(largest, (v_scaled + 1) / 2 + v_exponent_);
  const int wanted = std::max(0, largest - (kAdamLargestExponent - kAdamScaleSlack));
  // Back to unscaled as soon as it may be (largest is then 100 binary orders below what scales it again).
  if (wanted <= v_exponent_ && wanted >= v_exponent_ - kAdamScaleSlack && wanted != 0) return;
  // Exact, but for entries that underflow; ldexp per entry, since the factor alone may not be a double.
  const int shift = 2 * (v_exponent_ - wanted);
  v_ = v_.unaryExpr([shift](double v) { return std::ldexp(v, shift); });
  v_exponent_ = wanted;
}

void StepRule::SaveState(nlohmann::json* state) const {
  *state = {{"steps", steps_},
            {"m", std::vector<double>(m_.data(), m_.data() + m_.size())},
            {"v", std::vector<double>(v_.data(), v_.data() + v_.size())}};
  if (v_exponent_ != 0) (*state)["v_exponent"] = v_exponent_;  // absent in states from before it existed
}

void StepRule::LoadState(const nlohmann::json& state) {
  const auto m = state.at("m").get<std::vector<double>>();
  const auto v = state.at("v").get<std::vector<double>>();
  if (static_cast<Eigen::Index>(m.size()) != m_.size() || static_cast<Eigen::Index>(v.size()) != v_.size()) {
    throw std::invalid_argument("StepRule: saved moments have the wrong size");
  }
  const auto steps = JsonCounter(state.at("steps"));
  if (steps < 0) throw std::invalid_argument("StepRule: saved steps = " + Str(steps) + " must be >= 0");
  // Averages of finite estimates: m is never NaN (an overflow makes it infinite), v never below 0 or NaN.
  for (size_t i = 0; i < m.size(); ++i) {
    if (std::isnan(m[i])) {
      throw std::invalid_argument("StepRule: saved m[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(m[i]) + " is not a number");
    }
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] >= 0.0)) {
      throw std::invalid_argument("StepRule: saved v[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(v[i]) + " must be >= 0");
    }
  }
  int v_exponent = 0;
  if (state.contains("v_exponent")) {
    const nlohmann::json& e = state.at("v_exponent");
    if (!IsSavedBinaryExponent(e) || e.get<double>() < 0.0) {
      throw std::invalid_argument("StepRule: saved v_exponent = " + e.dump() +
                                  " must be a whole number in [0, 1024]");
    }
    v_exponent = e.get<int>();
  }
  m_ = Eigen::Map<const Eigen::VectorXd>(m.data(), static_cast<Eigen::Index>(m.size()));
  v_ = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  v_exponent_ = v_exponent;
  steps_ = steps;
}

}  // namespace sges
