#include "sges/cmaes/cmaes_options.h"

#include <cmath>

#include "core/validation.h"
#include "sges/core/format.h"
#include "sges/eval/thread_pool.h"

namespace sges {

bool CmaesOptions::IsValid(std::string* why) const {
  const auto fail = internal::Refuser(why);
  if (population != 0 && population < 2) {
    return fail("population (lambda) = " + Str(population) + " must be >= 2 (or 0 for 4 + floor(3 ln n))");
  }
  if (!(sigma0 >= 0.0) || !std::isfinite(sigma0)) {
    return fail("sigma0 = " + Str(sigma0) + " must be a finite number > 0 (or 0 for 0.01 / sqrt(n))");
  }
  if (!(eigen_gap >= 0.0) || !std::isfinite(eigen_gap)) {
    return fail("eigen_gap = " + Str(eigen_gap) +
                " must be a finite number >= 0 (0 for lambda/(c1+cmu)/n/10)");
  }
  // A finite limit, so that config.json (JSON has no infinity) records it; a condition number is >= 1.
  if (max_condition != 0.0 && !(max_condition >= 1.0 && std::isfinite(max_condition))) {
    return fail("max_condition = " + Str(max_condition) +
                " must be 0 (no stop) or a finite number >= 1 (a condition number)");
  }
  if (!IsValidThreadCount(threads)) {
    return fail("threads = " + Str(threads) + " must be between 1 and " + Str(kMaxThreads));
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
