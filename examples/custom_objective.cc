// Minimises your own black-box function: a FunctionObjective around a lambda, on two threads.
#include <iostream>

#include "sges/driver.h"

int main() {
  const int n = 200;
  const Eigen::VectorXd target = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  sges::FunctionObjective f(n, [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return (x - target).cwiseAbs().sum();  // non-smooth: no gradient needed
  });
  sges::SgesOptions options;
  options.es.seed = 42;
  options.es.num_directions = 20;
  options.es.sigma = 0.01;
  options.sampler.subspace_dim = 10;
  options.sampler.warmup = 10;
  options.step.kind = sges::StepKind::kAdam;
  options.step.learning_rate = 0.01;
  sges::RunOptions run;
  run.max_evaluations = 40000;
  const sges::RunResult r = sges::Minimize(f, Eigen::VectorXd::Zero(n), options, run, /*threads=*/2);
  std::cout << r.BriefReport() << "\n";
  // Exit status 1 unless the run took f = |x - target|_1 below a tenth of its start, sum |target| = 100.5 at
  // x = 0 (it reaches about 0.8).
  return r.final_loss < 0.1 * r.history.front().loss ? 0 : 1;
}
