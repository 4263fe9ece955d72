#include "sges/es/alpha_rule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/enum_names.h"
#include "core/validation.h"
#include "sges/core/format.h"

namespace sges {

namespace {
const internal::EnumNames<EmptyGroup> kEmptyGroups{
    "EmptyGroup", {{EmptyGroup::kFavour, "favour"}, {EmptyGroup::kSkip, "skip"}}};
}  // namespace

std::string ToString(EmptyGroup rule) { return kEmptyGroups.Name(rule); }

EmptyGroup EmptyGroupFromString(const std::string& text) { return kEmptyGroups.Parse(text, "empty_group"); }

const OptionsDescription<AlphaRuleOptions>& AlphaRuleOptions::Description() {
  using O = AlphaRuleOptions;
  static const auto d =
      OptionsDescription<O>("AlphaRuleOptions")
          .Add(&O::alpha0, "alpha0", "alpha0", "Initial alpha", NumberRange::Open(0, 1))
          .Add(&O::delta, "delta", "delta", "Alpha's multiplicative step delta > 1", NumberRange::Above(1))
          .Add(&O::alpha_max, "alpha_max", "alpha-max", "Upper clamp kappa1 of alpha",
               NumberRange::Open(0, 1))
          .Add(&O::alpha_min, "alpha_min", "alpha-min", "Lower clamp kappa2 of alpha",
               NumberRange::Open(0, 1))
          .AddNegated(&O::adaptive, "adaptive", "fixed-alpha", "Keep alpha at --alpha0 (no adaptation)")
          .AddChoice(&O::empty_group, "empty_group", "empty-group",
                     "Alpha's update when a group of directions is empty: favour (the paper's Eq. 3) or skip "
                     "(the authors' RL code)",
                     kEmptyGroups.type, kEmptyGroups.values);
  return d;
}

bool AlphaRuleOptions::IsValid(Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (alpha_min > alpha_max)
    return fail("alpha_min", Str(alpha_min), "must be <= alpha_max = " + Str(alpha_max));
  return true;
}

double UpdateAlpha(double alpha, std::optional<double> subspace_mean, std::optional<double> other_mean,
                   const AlphaRuleOptions& options) {
  if (!options.adaptive) return alpha;
  if (!subspace_mean && !other_mean) return alpha;
  if (options.empty_group == EmptyGroup::kSkip &&
      (!subspace_mean || !other_mean || *subspace_mean == 0.0 || *other_mean == 0.0)) {
    return alpha;
  }
  const bool subspace_better = !subspace_mean || (other_mean && *subspace_mean < *other_mean);
  if (subspace_better) return std::min(options.delta * alpha, options.alpha_max);
  return std::max(alpha / options.delta, options.alpha_min);
}

double UpdateAlphaOnProgress(double alpha, bool improved, const AlphaRuleOptions& options) {
  if (!options.adaptive) return alpha;
  if (improved) return std::min(options.delta * alpha, options.alpha_max);
  return std::max(alpha / options.delta, options.alpha_min);
}

}  // namespace sges
