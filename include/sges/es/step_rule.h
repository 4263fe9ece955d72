// Step rules turn a gradient estimate into a move of the iterate: SGD, momentum SGD and Adam.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sges/core/options_description.h"

namespace sges {

/// The kinds of step rule.
enum class StepKind {
  kSgd,       ///< x <- x - lr g.
  kMomentum,  ///< v <- beta v + (1 - beta) g; x <- x - lr v (the authors' RL code, beta = 0.9).
  kAdam,      ///< Kingma & Ba (2015) with bias correction.
};

/// Returns "sgd", "momentum" or "adam"; "invalid StepKind (n)" for n outside them.
std::string ToString(StepKind kind);
/// Parses "sgd", "momentum" or "adam"; throws std::invalid_argument naming the value otherwise.
StepKind StepKindFromString(const std::string& text);

/// Options of the step rule.
struct StepOptions {
  StepKind kind = StepKind::kSgd;  ///< Which rule.
  double learning_rate = 5e-4;     ///< eta; the paper's 0.5 / n at n = 1000.
  double momentum = 0.9;           ///< beta of kMomentum.
  double beta1 = 0.9;              ///< Adam's first-moment decay.
  double beta2 = 0.999;            ///< Adam's second-moment decay.
  double epsilon = 1e-8;           ///< Adam's denominator guard.
  double weight_decay = 0.0;       ///< L2 weight decay c: every rule steps along g + c x (0: none).

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<StepOptions>& Description();
  /// Returns true if usable; otherwise writes the offending field and value to why.
  bool IsValid(Refusal* why = nullptr) const;
};

/// Moves the iterate against a gradient estimate; holds the rule's moments.
class StepRule {
 public:
  /// Creates the rule for dimension n; throws std::invalid_argument on invalid options.
  StepRule(int n, const StepOptions& options);
  /// Updates x (n) in place from the estimate g (n), plus weight_decay x.
  void Apply(const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> x);
  /// Returns the options.
  const StepOptions& options() const { return options_; }
  /// Returns the number of steps applied (GradientEs applies one per iteration).
  std::int64_t steps() const { return steps_; }
  /// Writes the moments and step count (and v's scale exponent, when it is not 0).
  void SaveState(nlohmann::json* state) const;
  /// Restores what SaveState wrote; throws std::invalid_argument if the sizes differ, steps < 0, an m entry
  /// is NaN, a v entry is not >= 0 or v's scale exponent is not a whole number in [0, 1024].
  void LoadState(const nlohmann::json& state);

 private:
  // Keeps Adam's squares finite: v_ times 4^v_exponent_ is the second moment, and estimates enter it times
  // 2^-v_exponent_; 0 (no scaling) until an estimate's entries reach 2^kAdamLargestExponent.
  void RescaleSecondMoment(const Eigen::Ref<const Eigen::VectorXd>& g);
  // The rule's step along g.
  void Step(const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> x);

  StepOptions options_;
  Eigen::VectorXd decayed_;  // g + weight_decay x, when there is weight decay
  Eigen::VectorXd m_;        // momentum or Adam first moment
  Eigen::VectorXd v_;        // Adam second moment, times 4^-v_exponent_
  int v_exponent_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace sges
