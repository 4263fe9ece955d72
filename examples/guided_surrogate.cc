// Guided ES with a surrogate gradient of your own: a biased, noisy gradient guides the search (after the
// quadratic with a biased gradient of Maheswaranathan et al. 2019, at n = 100), against Vanilla ES on the
// same budget.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "sges/es/factories.h"

namespace {

constexpr int kN = 100, kIterations = 500, kPairs = 5;  // 10 evaluations per iteration, 5000 in all

// f(x) = |A x - b|^2 / 2 with a random A and b: a quadratic whose curvatures spread over decades.
struct Quadratic {
  Quadratic() : a(kN, kN), b(kN) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal;
    for (int i = 0; i < kN; ++i) {
      b[i] = normal(rng);
      for (int j = 0; j < kN; ++j) a(i, j) = normal(rng) / std::sqrt(kN);
    }
  }
  double operator()(const Eigen::VectorXd& x) const { return 0.5 * (a * x - b).squaredNorm(); }
  Eigen::VectorXd Gradient(const Eigen::VectorXd& x) const { return a.transpose() * (a * x - b); }
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
};

// The surrogate: the true gradient plus a fixed bias and fresh noise, each half its norm (about 35 degrees
// away from it): informative, but wrong in a way that averaging does not remove.
class Surrogate {
 public:
  explicit Surrogate(const Quadratic& f) : f_(f), bias_(Normal()) { bias_.normalize(); }
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) {
    const Eigen::VectorXd g = f_.Gradient(x);
    return g + 0.5 * g.norm() * (bias_ + Normal().normalized());
  }

 private:
  Eigen::VectorXd Normal() {
    Eigen::VectorXd v(kN);
    for (double& e : v) e = normal_(rng_);
    return v;
  }
  const Quadratic& f_;
  std::mt19937_64 rng_{4};
  std::normal_distribution<double> normal_;
  Eigen::VectorXd bias_;
};

// Runs the iterations of Ask and Tell and returns f at the last iterate.
double Run(sges::Strategy& es, const Quadratic& f) {
  std::vector<double> values;
  Eigen::VectorXd x(kN);
  for (int t = 0; t < kIterations; ++t) {
    const sges::CandidateBatch& batch = es.Ask();
    values.resize(batch.size());
    for (int j = 0; j < batch.size(); ++j) {
      batch.Point(j, x);
      values[j] = f(x);
    }
    es.Tell(values);
  }
  return f(es.current());
}

sges::GuidedEsOptions Options(double learning_rate) {
  sges::GuidedEsOptions o;
  o.es.seed = 1;
  o.es.num_directions = kPairs;
  o.es.sigma = 0.01;
  o.sampler.isotropic_weight = 0.5;  // half of E|eps|^2 in the surrogate's direction
  o.step.learning_rate = learning_rate;
  return o;
}

double GuidedEs(const Quadratic& f, double learning_rate) {
  Surrogate surrogate(f);
  sges::GuidedEsOptions o = Options(learning_rate);
  std::unique_ptr<sges::GradientEs> es;
  // Asked at every Ask, once es exists: one surrogate gradient (a column) at the current iterate.
  o.sampler.surrogates = [&](std::int64_t) { return Eigen::MatrixXd(surrogate(es->current())); };
  es = sges::MakeGuidedEs(Eigen::VectorXd::Zero(kN), o);
  return Run(*es, f);
}

double VanillaEs(const Quadratic& f, double learning_rate) {
  const sges::GuidedEsOptions o = Options(learning_rate);
  return Run(*sges::MakeVanillaEs(Eigen::VectorXd::Zero(kN), {o.es, o.step}), f);
}

}  // namespace

int main() {
  const Quadratic f;
  // Each algorithm at its best learning rate of four (the larger ones make Guided ES diverge: its estimate's
  // mean is the gradient times Cov(eps), a + n (1 - a) = 50.5 along the surrogate here, a = 0.5 elsewhere).
  double guided = std::numeric_limits<double>::infinity(), vanilla = guided;
  for (double eta : {0.05, 0.02, 0.01, 0.005}) {
    const double g = GuidedEs(f, eta), v = VanillaEs(f, eta);
    std::cout << "eta " << eta << ": Guided ES " << g << ", Vanilla ES " << v << "\n";
    guided = std::min(guided, g);
    vanilla = std::min(vanilla, v);
  }
  std::cout << "f = " << f(Eigen::VectorXd::Zero(kN)) << " at x = 0; after " << kIterations * 2 * kPairs
            << " evaluations, at the best eta of each: " << guided << " with the surrogate (Guided ES), "
            << vanilla << " without (Vanilla ES)\n";
  return guided < vanilla ? 0 : 1;  // exit status 1 if the surrogate did not help
}
