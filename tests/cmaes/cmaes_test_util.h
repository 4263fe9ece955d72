// Helpers shared by the CMA-ES and sep-CMA-ES tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

#include "sges/cmaes/cmaes_base.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/driver.h"
#include "sges/eval/evaluator.h"
#include "sges/objective.h"

namespace sges::testing {

/// Returns the default options but for seed and sigma0.
inline CmaesOptions SeededOptions(std::uint64_t seed, double sigma0) {
  CmaesOptions o;
  o.seed = seed;
  o.sigma0 = sigma0;
  return o;
}

/// f(x) = |x_0| in dimension 3: flat along x_1 and x_2, so the model's condition number grows without bound.
inline const FunctionObjective& AbsX0() {
  static const FunctionObjective f(3,
                                   [](const Eigen::Ref<const Eigen::VectorXd>& x) { return std::abs(x[0]); });
  return f;
}

/// The options of the AbsX0 runs: seed 1, sigma0 1, lambda 20 and max_condition.
inline CmaesOptions AbsX0Options(double max_condition) {
  CmaesOptions o = SeededOptions(1, 1.0);
  o.population = 20;
  o.max_condition = max_condition;
  return o;
}

/// Runs strategy on f serially until budget evaluations are spent.
inline RunResult RunOn(Strategy& strategy, const Objective& f, std::int64_t budget) {
  SerialEvaluator ev;
  RunOptions run;
  run.max_evaluations = budget;
  return Minimize(strategy, f, ev, run);
}

/// Returns f at every candidate of batch.
inline std::vector<double> Values(const CandidateBatch& batch, const Objective& f) {
  std::vector<double> values(static_cast<size_t>(batch.size()));
  Eigen::VectorXd x(batch.dimension());
  for (int j = 0; j < batch.size(); ++j) {
    batch.Point(j, x);
    values[j] = f.Evaluate(x, batch.key(j));
  }
  return values;
}

/// Runs iterations of strategy on f: each Ask told f's values at its candidates.
inline void Iterate(Strategy& strategy, const Objective& f, std::int64_t iterations) {
  for (std::int64_t t = 0; t < iterations; ++t) strategy.Tell(Values(strategy.Ask(), f));
}

/// Returns sigma before the first and after each of iterations of strategy on f.
inline std::vector<double> SigmaTrace(CmaesBase& strategy, const Objective& f, int iterations) {
  std::vector<double> sigma = {strategy.sigma()};
  for (int t = 0; t < iterations; ++t) {
    Iterate(strategy, f, 1);
    sigma.push_back(strategy.sigma());
  }
  return sigma;
}

/// Replaces the bad.size() best (lowest) of *values by bad, in the order of their indices, and the same
/// entries of *huge by 1e300: a finite value that ranks as worst as the non-finite ones do.
inline void ReplaceBest(const std::vector<double>& bad, std::vector<double>* values,
                        std::vector<double>* huge) {
  std::vector<int> idx(values->size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int i, int j) { return (*values)[i] < (*values)[j]; });
  std::sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(bad.size()));
  for (size_t k = 0; k < bad.size(); ++k) {
    (*values)[idx[k]] = bad[k];
    (*huge)[idx[k]] = 1e300;
  }
}

/// Expects the histories of a and b to match row for row, to the bit.
inline void ExpectSameHistory(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) EXPECT_TRUE(a.history[i].SameAs(b.history[i])) << "row " << i;
}

/// Returns true if the two batches describe bit-identical candidates.
inline bool SameCandidates(const CandidateBatch& a, const CandidateBatch& b) {
  if (a.size() != b.size() || a.dimension() != b.dimension()) return false;
  Eigen::VectorXd xa(a.dimension()), xb(b.dimension());
  for (int j = 0; j < a.size(); ++j) {
    a.Point(j, xa);
    b.Point(j, xb);
    if (xa != xb) return false;
  }
  return true;
}

/// Runs a and b side by side on f for iterations, asserting bit-identical candidates at every one.
inline void ExpectSameCandidatesFor(Strategy& a, Strategy& b, const Objective& f, int iterations) {
  for (int t = 0; t < iterations; ++t) {
    const CandidateBatch& ca = a.Ask();
    const CandidateBatch& cb = b.Ask();
    ASSERT_TRUE(SameCandidates(ca, cb)) << "iteration " << a.iteration();
    a.Tell(Values(ca, f));
    b.Tell(Values(cb, f));
  }
}

/// Expects the mean, step size and both paths of a and b to be bit-identical.
inline void ExpectSameBaseState(const CmaesBase& a, const CmaesBase& b) {
  EXPECT_EQ(a.iteration(), b.iteration());
  EXPECT_TRUE(a.current() == b.current());
  EXPECT_EQ(a.sigma(), b.sigma());
  EXPECT_TRUE(a.sigma_path() == b.sigma_path());
  EXPECT_TRUE(a.covariance_path() == b.covariance_path());
}

/// f(x) = sum_i x_i: a linear function, on which sigma must grow.
inline FunctionObjective LinearObjective(int n) {
  return FunctionObjective(
      n, [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x.sum(); }, nullptr, "linear");
}

}  // namespace sges::testing
