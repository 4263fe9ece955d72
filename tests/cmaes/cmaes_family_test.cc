// Tests that hold alike for Cmaes and SepCmaes, typed over both: the step size grows on a linear function,
// and non-finite values rank worst.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "cmaes_test_util.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

using testing::ExpectSameBaseState;
using testing::ReplaceBest;
using testing::SameCandidates;
using testing::SeededOptions;
using testing::Values;

template <typename S>
class CmaesFamily : public ::testing::Test {};

// Names each instantiation after its strategy: CmaesFamily/Cmaes.*, CmaesFamily/SepCmaes.*.
struct StrategyName {
  template <typename S>
  static std::string GetName(int) {
    return std::is_same_v<S, Cmaes> ? "Cmaes" : "SepCmaes";
  }
};

using Strategies = ::testing::Types<Cmaes, SepCmaes>;
TYPED_TEST_SUITE(CmaesFamily, Strategies, StrategyName);

// The model a strategy adapts beside its mean, step size and paths: C, or SepCmaes's variances.
Eigen::MatrixXd Model(const Cmaes& s) { return s.covariance(); }
Eigen::MatrixXd Model(const SepCmaes& s) { return s.variances(); }

TYPED_TEST(CmaesFamily, StepSizeGrowsOnALinearFunction) {
  const int n = 10;
  TypeParam s(Eigen::VectorXd::Zero(n), SeededOptions(3, 1e-3));
  const std::vector<double> sigma = testing::SigmaTrace(s, testing::LinearObjective(n), 60);
  std::printf("linear n=10 (%s): sigma after 10, 30, 60 iterations: %.3g %.3g %.3g\n", s.name().c_str(),
              sigma[10], sigma[30], sigma[60]);
  EXPECT_GT(sigma[10], sigma[0]);
  EXPECT_GT(sigma[30], 10.0 * sigma[10]);
  EXPECT_GT(sigma[60], 10.0 * sigma[30]);
  for (int t = 10; t < 60; ++t) EXPECT_GT(sigma[t + 1], sigma[t]) << "iteration " << t;
}

TYPED_TEST(CmaesFamily, NonFiniteValuesAreRankedWorst) {
  const int n = 6;
  Sphere f(n);
  TypeParam with_nan(InitialPoint(5, n), SeededOptions(5, 0.3));
  TypeParam with_huge(InitialPoint(5, n), SeededOptions(5, 0.3));
  for (int t = 0; t < 15; ++t) {
    const CandidateBatch& a = with_nan.Ask();
    const CandidateBatch& b = with_huge.Ask();
    ASSERT_TRUE(SameCandidates(a, b));
    std::vector<double> va = Values(a, f), vb = va;
    // The three best candidates become NaN, +inf and -inf (all worst) in one run and 1e300 in the other.
    ReplaceBest({std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                 -std::numeric_limits<double>::infinity()},
                &va, &vb);
    with_nan.Tell(va);
    with_huge.Tell(vb);
    ExpectSameBaseState(with_nan, with_huge);
    EXPECT_TRUE(Model(with_nan) == Model(with_huge));
  }
}

}  // namespace
}  // namespace sges
