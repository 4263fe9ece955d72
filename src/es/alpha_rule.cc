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

bool AlphaRuleOptions::IsValid(std::string* why) const {
  const auto fail = internal::Refuser(why);
  if (!(alpha_min > 0.0 && alpha_min < 1.0))
    return fail("alpha_min (kappa2) = " + Str(alpha_min) + " must be in (0, 1)");
  if (!(alpha_max > 0.0 && alpha_max < 1.0))
    return fail("alpha_max (kappa1) = " + Str(alpha_max) + " must be in (0, 1)");
  if (alpha_min > alpha_max) {
    return fail("alpha_min (" + Str(alpha_min) + ") must be <= alpha_max (" + Str(alpha_max) + ")");
  }
  if (!(delta > 1.0)) return fail("delta = " + Str(delta) + " must be > 1");
  if (!(alpha0 > 0.0 && alpha0 < 1.0)) return fail("alpha0 = " + Str(alpha0) + " must be in (0, 1)");
  if (!kEmptyGroups.Has(empty_group)) return fail(kEmptyGroups.NotOne("empty_group", empty_group));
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
