// Tests of SepCmaes: the scaled learning rates, convergence, positive variances, the condition stop,
// options, determinism and checkpoint/resume (what holds for Cmaes too: cmaes_family_test.cc).
#include "sges/cmaes/sep_cmaes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmaes_test_util.h"
#include "edited_state.h"
#include "sges/cmaes/cmaes.h"
#include "sges/core/format.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

using testing::AbsX0;
using testing::AbsX0Options;
using testing::Edited;
using testing::ExpectRefusedAndKept;
using testing::ExpectSameBaseState;
using testing::ExpectSameCandidatesFor;
using testing::ExpectSameHistory;
using testing::Iterate;
using testing::RunOn;
using testing::SavedState;
using testing::SeededOptions;
using testing::Values;

// f(x) = sum_i 10^(4 i / (n - 1)) x_i^2: separable, condition number 1e4.
FunctionObjective Ellipsoid(int n) {
  return FunctionObjective(n, [n](const Eigen::Ref<const Eigen::VectorXd>& x) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += std::pow(10.0, 4.0 * i / (n - 1)) * x[i] * x[i];
    return s;
  });
}

TEST(SepCmaes, LearningRatesAreTheFullOnesTimesNPlus2Over3) {
  for (int n : {10, 100, 1000}) {
    CmaesOptions o;
    o.population = 20;
    const CmaesParameters f = CmaesParameters::Make(n, 20, true, 1.0);
    const SepCmaes sep(Eigen::VectorXd::Zero(n), o);
    const CmaesParameters& s = sep.parameters();
    EXPECT_NEAR(s.c1, f.c1 * (n + 2.0) / 3.0, 1e-15);
    EXPECT_NEAR(s.c_mu, std::min(1.0 - s.c1, f.c_mu * (n + 2.0) / 3.0), 1e-15);
    // Weights, paths and damping are those of the full model; only the negative weights see the new rates.
    EXPECT_TRUE(s.weights.head(s.mu) == f.weights.head(f.mu));
    EXPECT_EQ(s.c_sigma, f.c_sigma);
    EXPECT_EQ(s.d_sigma, f.d_sigma);
    EXPECT_EQ(s.c_c, f.c_c);
    const double alpha = std::min({1.0 + s.c1 / s.c_mu, 1.0 + 2.0 * s.mu_eff_minus / (s.mu_eff + 2.0),
                                   (1.0 - s.c1 - s.c_mu) / (n * s.c_mu)});
    EXPECT_NEAR(s.weights.tail(s.lambda - s.mu).sum(), -alpha, 1e-14) << "n = " << n;
  }
}

TEST(SepCmaes, ConvergesOnSphereInDimension30) {
  const int n = 30;
  SepCmaes sep(InitialPoint(2016, n), SeededOptions(2016, 0.5));
  Sphere f(n);
  const RunResult r = RunOn(sep, f, 5'000);
  std::printf("sphere n=30, lambda=14, 5000 evaluations: final loss %.3g\n", r.final_loss);
  // Measured 2.8e-14 from a start at loss ~30; the bound leaves a factor ~350.
  EXPECT_LT(r.final_loss, 1e-11);
}

TEST(SepCmaes, LearnsTheAxisScalesOfASeparableEllipsoid) {
  const int n = 10;
  SepCmaes sep(InitialPoint(3, n), SeededOptions(3, 0.5));
  const FunctionObjective f = Ellipsoid(n);
  const RunResult r = RunOn(sep, f, 3'000);
  const Eigen::VectorXd& c = sep.variances();
  std::printf("ellipsoid n=10 (cond 1e4), 3000 evaluations: final loss %.3g, c_0 / c_9 = %.3g\n",
              r.final_loss, c[0] / c[n - 1]);
  EXPECT_LT(r.final_loss, 1e-15);  // measured 5.3e-18 (factor ~200); c_0 / c_9 measured 1.05e4
  // The ideal C is the inverse Hessian: c_0 / c_9 = 1e4. Require the right order of magnitude.
  EXPECT_GT(c[0] / c[n - 1], 1e3);
  EXPECT_LT(c[0] / c[n - 1], 1e5);
}

TEST(SepCmaes, VariancesStayPositive) {
  const int n = 10;
  SepCmaes sep(InitialPoint(7, n), SeededOptions(7, 0.5));
  Rosenbrock f(n);
  for (int t = 1; t <= 400; ++t) {
    sep.Tell(Values(sep.Ask(), f));
    ASSERT_TRUE(sep.variances().allFinite()) << "iteration " << t;
    ASSERT_GT(sep.variances().minCoeff(), 0.0) << "iteration " << t;
  }
}

TEST(SepCmaes, InvalidOptionsThrowNamingTheField) {
  CmaesOptions o;
  o.population = 1;
  EXPECT_THROW(SepCmaes(Eigen::VectorXd::Zero(3), o), std::invalid_argument);
  o = CmaesOptions{};
  o.sigma0 = -1.0;
  try {
    SepCmaes sep(Eigen::VectorXd::Zero(3), o);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CmaesOptions: sigma0 = -1 must be a finite number > 0 (or 0 for 0.01 / sqrt(n))");
  }
  o = CmaesOptions{};
  o.eigen_gap = -2.0;  // unused by SepCmaes, but still validated
  EXPECT_THROW(SepCmaes(Eigen::VectorXd::Zero(3), o), std::invalid_argument);
  EXPECT_THROW(SepCmaes(Eigen::VectorXd(), CmaesOptions{}), std::invalid_argument);
  o = CmaesOptions{};
  o.max_condition = -1.0;
  try {
    SepCmaes sep(Eigen::VectorXd::Zero(3), o);
    ADD_FAILURE() << "no throw";
  } catch (const OptionError& e) {
    EXPECT_EQ(std::string(e.what()),
              "CmaesOptions: max_condition = -1 must be a finite number >= 1 (or 0 for no stop)");
    EXPECT_EQ(e.key(), "cmaes-max-cond");
  }
}

// On AbsX0 (seed 1, sigma0 1, lambda 20) the variance of x_0 shrinks while the others, on which f is flat,
// do not, so their ratio diverges (about x2.3 per iteration; 1e172 after 400 iterations).
TEST(SepCmaes, StopsOnceTheConditionNumberOfTheVariancesPassesMaxCondition) {
  // Without the stop: the condition number is max c / min c after every iteration, and runs on to the budget.
  SepCmaes off(Eigen::VectorXd::Zero(3), AbsX0Options(0.0));
  std::vector<double> condition = {off.condition_number()};
  for (int t = 0; t < 100; ++t) {
    off.Tell(Values(off.Ask(), AbsX0()));
    EXPECT_EQ(off.condition_number(), off.variances().maxCoeff() / off.variances().minCoeff());
    EXPECT_EQ(off.StopReason(), "");
    condition.push_back(off.condition_number());
  }
  EXPECT_EQ(condition[0], 1.0);
  EXPECT_GT(condition[100], 1e40);
  SepCmaes off_run(Eigen::VectorXd::Zero(3), AbsX0Options(0.0));
  const RunResult r_off = RunOn(off_run, AbsX0(), 20 * 100);
  EXPECT_EQ(r_off.termination, Termination::kBudgetExhausted);
  EXPECT_EQ(r_off.iterations, 100);
  for (const double limit : {1e8, 1e14}) {
    SepCmaes sep(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
    const RunResult r = RunOn(sep, AbsX0(), 20 * 100);
    ASSERT_EQ(r.termination, Termination::kStrategyStopped) << r.message;
    const std::int64_t t = r.iterations;
    std::printf(
        "sep-CMA-ES |x_0|, n = 3, lambda = 20, max_condition %g: stopped after %lld iterations (%s)\n", limit,
        static_cast<long long>(t), r.message.c_str());
    EXPECT_GT(condition[t], limit);
    EXPECT_LE(condition[t - 1], limit);
    EXPECT_EQ(r.message, sep.StopReason());
    EXPECT_EQ(r.message.rfind("SepCmaes: condition number of C ", 0), 0u) << r.message;
    EXPECT_NE(r.message.find(" > max_condition " + Str(limit) + " at iteration " + Str(t)), std::string::npos)
        << r.message;
    for (std::size_t i = 0; i < r.history.size(); ++i)
      EXPECT_TRUE(r.history[i].SameAs(r_off.history[i])) << "row " << i;
  }
  // Measured: 33 iterations with GCC 12 -O3 -march=native (4.5e13 after 32, 1.16e14 after 33); the
  // condition number grows about 2.5x per iteration there, so another rounding moves it by one or two.
  SepCmaes sep(Eigen::VectorXd::Zero(3), AbsX0Options(CmaesOptions{}.max_condition));
  EXPECT_NEAR(static_cast<double>(RunOn(sep, AbsX0(), 20 * 100).iterations), 33.0, 3.0);
}

TEST(SepCmaes, TheStopSurvivesSaveAndLoad) {
  SepCmaes straight(Eigen::VectorXd::Zero(3), AbsX0Options(1e14));
  Iterate(straight, AbsX0(), 20);
  nlohmann::json state = SavedState(straight);
  EXPECT_EQ(state.at("model").size(), 1u);  // c_diag only: the stop is a function of it
  SepCmaes resumed(Eigen::VectorXd::Zero(3), AbsX0Options(1e14));
  resumed.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_EQ(resumed.condition_number(), straight.condition_number());
  const RunResult a = RunOn(straight, AbsX0(), 20 * 100), b = RunOn(resumed, AbsX0(), 20 * 100);
  ASSERT_EQ(a.termination, Termination::kStrategyStopped);
  EXPECT_EQ(b.termination, Termination::kStrategyStopped);
  EXPECT_EQ(b.iterations, a.iterations);
  EXPECT_EQ(b.message, a.message);
  EXPECT_TRUE(b.final_x == a.final_x);
  straight.SaveState(&state);
  SepCmaes stopped(Eigen::VectorXd::Zero(3), AbsX0Options(1e14));
  stopped.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_EQ(stopped.StopReason(), straight.StopReason());
  EXPECT_NE(stopped.StopReason(), "");
}

TEST(SepCmaes, SameSeedGivesTheSameHistory) {
  const int n = 40;
  Rastrigin f(n);
  SepCmaes a(InitialPoint(42, n), SeededOptions(42, 0.4));
  SepCmaes b(InitialPoint(42, n), SeededOptions(42, 0.4));
  ExpectSameHistory(RunOn(a, f, 3'000), RunOn(b, f, 3'000));
  EXPECT_TRUE(a.variances() == b.variances());
}

// The state of 10 iterations on the 6-dimensional Sphere, for the LoadState tests to edit.
nlohmann::json SphereStateAfterTenIterations() {
  SepCmaes a(InitialPoint(3, 6), SeededOptions(1, 0.5));
  Iterate(a, Sphere(6), 10);
  return SavedState(a);
}

TEST(SepCmaes, LoadStateRefusesAStepSizeOrIterationNoRunProduces) {
  const nlohmann::json saved = SphereStateAfterTenIterations();
  SepCmaes b(Eigen::VectorXd::Zero(6), SeededOptions(1, 0.5));
  Iterate(b, Sphere(6), 1);  // differs from the saved state
  ExpectRefusedAndKept(b, Edited(saved, "/sigma", -1.0), "SepCmaes: saved sigma = -1 must be > 0");
  ExpectRefusedAndKept(b, Edited(saved, "/iteration", -3), "SepCmaes: saved iteration = -3 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/model/c_diag", std::vector<double>(5, 1.0)),
                       "SepCmaes: state field 'c_diag' has 5 entries, expected 6");
}

// A finite negative variance, and a non-finite path where every sample was finite, are refused naming the
// field and value, the strategy left as it was. What an underflow or an overflow leaves loads: a variance
// of 0, +-inf or NaN, and then a non-finite p_c entry beside it.
TEST(SepCmaes, LoadStateRefusesVariancesAndPathsNoRunProduces) {
  const nlohmann::json saved = SphereStateAfterTenIterations();
  SepCmaes b(Eigen::VectorXd::Zero(6), SeededOptions(1, 0.5));
  Iterate(b, Sphere(6), 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ExpectRefusedAndKept(b, Edited(saved, "/model/c_diag/2", -0.5),
                       "SepCmaes: saved c_diag[2] = -0.5 must be >= 0 (a finite variance is never negative)");
  ExpectRefusedAndKept(b, Edited(saved, "/p_sigma/5", nan),
                       "SepCmaes: saved p_sigma[5] = nan must be finite");
  ExpectRefusedAndKept(
      b, Edited(saved, "/p_c/1", nan),
      "SepCmaes: saved p_c[1] = nan must be finite (a decayed sum of samples whose entry 1 was "
      "finite)");
  ExpectRefusedAndKept(b, Edited(saved, "/p_c/0", -inf), "SepCmaes: saved p_c[0] = -inf must be finite");
  for (const nlohmann::json& edited :
       {Edited(saved, "/model/c_diag/1", 0.0), Edited(Edited(saved, "/model/c_diag/1", inf), "/p_c/1", nan),
        Edited(Edited(saved, "/model/c_diag/1", -inf), "/p_c/1", -inf),
        Edited(Edited(saved, "/model/c_diag/1", nan), "/p_c/1", nan)}) {
    b.LoadState(edited);
    nlohmann::json back;
    b.SaveState(&back);
    EXPECT_EQ(nlohmann::json::to_cbor(back), nlohmann::json::to_cbor(edited)) << edited["model"].dump();
  }
}

// On a flat objective (every value ties, so selection is by index) the variances drift down until one
// underflows to 0 after about 20000 iterations in dimension 3; the state is saved so and must load again.
TEST(SepCmaes, VarianceUnderflowsToZeroOnAFlatObjectiveAndTheStateLoads) {
  const FunctionObjective flat(3, [](const Eigen::Ref<const Eigen::VectorXd>&) { return 1.0; });
  SepCmaes a(Eigen::VectorXd::Zero(3), SeededOptions(1, 1.0));
  while (a.iteration() < 40000 && !(a.variances().minCoeff() == 0.0)) a.Tell(Values(a.Ask(), flat));
  ASSERT_EQ(a.variances().minCoeff(), 0.0);
  std::printf("flat objective, n = 3: a variance is 0 after %lld iterations\n",
              static_cast<long long>(a.iteration()));
  SepCmaes b(Eigen::VectorXd::Zero(3), SeededOptions(1, 1.0));
  b.LoadState(nlohmann::json::from_cbor(nlohmann::json::to_cbor(SavedState(a))));
  EXPECT_TRUE(b.variances() == a.variances());
}

TEST(SepCmaes, SaveAndLoadMidRunContinuesBitIdentically) {
  const int n = 9;
  Rosenbrock f(n);
  const CmaesOptions o = SeededOptions(77, 0.4);
  SepCmaes straight(InitialPoint(77, n), o);
  Iterate(straight, f, 17);
  SepCmaes resumed(Eigen::VectorXd::Zero(n), o);
  resumed.LoadState(nlohmann::json::parse(SavedState(straight).dump()));
  ExpectSameCandidatesFor(straight, resumed, f, 40);
  ExpectSameBaseState(straight, resumed);
  EXPECT_TRUE(straight.variances() == resumed.variances());
  const nlohmann::json cma_state = SavedState(Cmaes(Eigen::VectorXd::Zero(n), o));
  EXPECT_THROW(resumed.LoadState(cma_state), std::invalid_argument);  // another strategy's state
}

}  // namespace
}  // namespace sges
