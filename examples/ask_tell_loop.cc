// Drives a strategy by hand: Ask for candidates, evaluate them however you like, Tell the values.
#include <iostream>
#include <vector>

#include "sges/es/factories.h"
#include "sges/problems/functions.h"

int main() {
  const int n = 50;
  sges::Rastrigin f(n);
  sges::SgesOptions options;
  options.es.seed = 1;
  options.es.num_directions = 10;
  options.es.sigma = 0.01;
  options.sampler.subspace_dim = 5;
  options.sampler.warmup = 5;
  options.step.learning_rate = 1e-3;
  const Eigen::VectorXd x0 = sges::InitialPoint(1, n);
  const double start = f.Evaluate(x0, {});
  auto strategy = sges::MakeSges(x0, options);
  std::vector<double> values;
  Eigen::VectorXd x(n);
  for (int t = 0; t < 200; ++t) {
    const sges::CandidateBatch& batch = strategy->Ask();
    values.resize(batch.size());
    for (int j = 0; j < batch.size(); ++j) {
      batch.Point(j, x);  // candidate j = center + coefficient[j] * direction
      values[j] = f.Evaluate(x, batch.key(j));
    }
    strategy->Tell(values);
  }
  const double end = f.Evaluate(strategy->current(), {});
  std::cout << "f from " << start << " to " << end << " after 200 iterations, alpha "
            << strategy->info().alpha << "\n";
  // Exit status 1 unless the loop brought f at least 10% below its start (it takes it from 498 to 360).
  return end < 0.9 * start ? 0 : 1;
}
