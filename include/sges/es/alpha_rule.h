// The adaptive probability of drawing from the gradient subspace (paper Eq. 3).
#pragma once

#include <optional>
#include <string>

#include "sges/core/options_description.h"

namespace sges {

/// What the alpha rule does in an iteration where one group of directions is empty.
enum class EmptyGroup {
  kFavour,  ///< The empty group counts as the better one (the paper's Eq. 3 as written).
  kSkip,    ///< alpha is unchanged, and a group mean of exactly 0 counts as empty (the authors' RL code).
};

/// Returns "favour" or "skip"; "invalid EmptyGroup (n)" for n outside them.
std::string ToString(EmptyGroup rule);
/// Parses "favour" or "skip"; throws std::invalid_argument naming the value otherwise.
EmptyGroup EmptyGroupFromString(const std::string& text);

/// Constants of the alpha rule; the defaults are the authors' black-box settings.
struct AlphaRuleOptions {
  double alpha0 = 0.5;     ///< Initial alpha.
  double delta = 1.005;    ///< Multiplicative step (> 1); the RL code uses 1.05.
  double alpha_max = 0.7;  ///< kappa1, upper clamp; RL: 0.8.
  double alpha_min = 0.3;  ///< kappa2, lower clamp; RL: 0.1.
  bool adaptive = true;    ///< false keeps alpha at alpha0 (the fixed-alpha ablation of Fig. 4a).
  EmptyGroup empty_group = EmptyGroup::kFavour;  ///< The update when a group is empty.

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<AlphaRuleOptions>& Description();
  /// Returns true if the options are usable; otherwise writes the offending field and value to why.
  bool IsValid(Refusal* why = nullptr) const;
};

/// Returns the next alpha from the mean min(f+, f-) of the subspace group and of the other group.
///
/// A subspace group that did better (lower) raises alpha to min(delta alpha, alpha_max); otherwise alpha
/// falls to max(alpha / delta, alpha_min). With EmptyGroup::kFavour an empty group counts as the better
/// one; with kSkip an empty group, or a group mean of exactly 0, leaves alpha unchanged. When both groups
/// are empty alpha is unchanged.
double UpdateAlpha(double alpha, std::optional<double> subspace_mean, std::optional<double> other_mean,
                   const AlphaRuleOptions& options);

/// Returns min(delta alpha, alpha_max) if improved, else max(alpha / delta, alpha_min); alpha itself if the
/// rule is not adaptive. The rule of Mixing::kBlend, which has no groups to compare.
double UpdateAlphaOnProgress(double alpha, bool improved, const AlphaRuleOptions& options);

}  // namespace sges
