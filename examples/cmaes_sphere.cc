// CMA-ES on the 100-dimensional Sphere through the Minimize loop (the example of docs/algorithms/cmaes.md).
#include <cstdio>

#include "sges/cmaes/cmaes.h"
#include "sges/driver.h"
#include "sges/problems/functions.h"

int main() {
  const int n = 100;
  sges::Sphere f(n);
  sges::CmaesOptions options;
  options.seed = 2016;
  options.population = 20;  // lambda; 0 would take 4 + floor(3 ln n) = 17
  options.sigma0 = 0.5;
  sges::Cmaes cma(sges::InitialPoint(options.seed, n), options);
  auto evaluator = sges::MakeEvaluator(/*threads=*/2);
  sges::RunOptions run;
  run.max_evaluations = 20'000;
  const sges::RunResult result = sges::Minimize(cma, f, *evaluator, run);
  std::printf("%s\nsigma = %g, eigendecompositions = %lld\n", result.BriefReport().c_str(), cma.sigma(),
              static_cast<long long>(cma.eigen_count()));
  // CMA-ES converges linearly on the Sphere: exit status 1 unless the budget took f below 1e-6 of its start
  // (it reaches about 1e-16).
  return result.final_loss < 1e-6 * result.history.front().loss ? 0 : 1;
}
