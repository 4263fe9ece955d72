#include "sges/cmaes/cmaes_options.h"

#include <cmath>

#include "core/validation.h"
#include "sges/core/format.h"
#include "sges/eval/thread_pool.h"

namespace sges {

const OptionsDescription<CmaesOptions>& CmaesOptions::Description() {
  using O = CmaesOptions;
  // max_condition is finite, so that a config file (JSON has no infinity) records it.
  static const auto d =
      OptionsDescription<O>("CmaesOptions")
          .Add(&O::seed, "seed", "seed", "Run seed: every candidate is a function of it")
          .Add(&O::population, "population", "lambda", "CMA-ES population lambda: candidates per iteration",
               NumberRange::AtLeast(2).Or(0, "4 + floor(3 ln n)"))
          .Alias("cmaes-pop")
          .Add(&O::sigma0, "sigma0", "sigma", "Initial step size sigma0",
               NumberRange::Above(0).Or(0, "0.01 / sqrt(n)"))
          .Add(&O::active, "active", "cmaes-active", "CMA-ES: negative weights for the lambda - mu worst")
          .Add(&O::eigen_gap, "eigen_gap", "eigen-gap",
               "CMA-ES generations between eigendecompositions (0: min(lambda, n) / (c1 + cmu) / n / 10)",
               NumberRange::AtLeast(0))
          .Add(&O::threads, "threads", "cmaes-threads",
               "CMA-ES threads for its n x n products (same results)", NumberRange::Closed(1, kMaxThreads))
          .Add(&O::max_condition, "max_condition", "cmaes-max-cond",
               "CMA-ES: stop once C's condition number exceeds this (pycma's tolconditioncov)",
               NumberRange::AtLeast(1).Or(0, "no stop"))
          .Nest(&O::restart, "restart", RestartOptions::Description())
          .Nest(&O::bounds, "bounds", BoundsOptions::Description());
  return d;
}

bool CmaesOptions::IsValid(Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (Refusal r; !restart.IsValid(&r)) return fail(Refusal{"restart." + r.field, r.key, r.value, r.reason});
  return true;
}

bool CmaesOptions::IsValid(int n, Refusal* why) const {
  if (!IsValid(why)) return false;
  Refusal r;
  if (!bounds.IsValid(n, &r)) {
    r.field = "bounds." + r.field;
    if (why) *why = std::move(r);
    return false;
  }
  return true;
}

int CmaesOptions::ResolvedPopulation(int n) const {
  if (population > 0) return population;
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));
}

double CmaesOptions::ResolvedSigma0(int n) const {
  if (sigma0 > 0.0) return sigma0;
  return 0.01 / std::sqrt(static_cast<double>(n));
}

}  // namespace sges
