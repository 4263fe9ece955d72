// Minimises the 1000-D Sphere with SGES in the paper's setting and prints the summary.
#include <cmath>
#include <iostream>

#include "sges/sges.h"

int main() {
  const int n = 1000;
  sges::Sphere f(n);
  sges::SgesOptions options;
  options.es.seed = 2016;
  options.es.sigma = 0.01 / std::sqrt(double(n));
  options.step.learning_rate = 0.5 / n;
  const sges::RunResult result = sges::Minimize(f, sges::InitialPoint(2016, n), options);
  std::cout << result.BriefReport() << "\n";
  return result.final_loss < 0.1 ? 0 : 1;
}
