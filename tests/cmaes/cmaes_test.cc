// Tests of Cmaes: convergence, the covariance invariants, the condition stop, options, determinism and
// checkpoint/resume (what holds for SepCmaes too: cmaes_family_test.cc).
#include "sges/cmaes/cmaes.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cmaes_test_util.h"
#include "edited_state.h"
#include "refusal.h"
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
using testing::LinearObjective;
using testing::RunOn;
using testing::SavedState;
using testing::SeededOptions;
using testing::Values;

TEST(Cmaes, DefaultParametersAreTheTutorials) {
  const int n = 10;
  Cmaes cma(Eigen::VectorXd::Zero(n), CmaesOptions{});
  const CmaesParameters& p = cma.parameters();
  EXPECT_EQ(p.lambda, 10);  // 4 + floor(3 ln 10)
  EXPECT_EQ(p.mu, 5);
  EXPECT_DOUBLE_EQ(cma.sigma(), 0.01 / std::sqrt(10.0));
  EXPECT_NEAR(p.weights.head(p.mu).sum(), 1.0, 1e-15);
  for (int i = 1; i < p.mu; ++i) EXPECT_LT(p.weights[i], p.weights[i - 1]);
  EXPECT_NEAR(p.mu_eff, 3.1672992814107026, 1e-12);
  EXPECT_NEAR(p.c1, 2.0 / (11.3 * 11.3 + p.mu_eff), 1e-15);
  EXPECT_NEAR(p.c_mu, 2.0 * (p.mu_eff - 2.0 + 1.0 / p.mu_eff) / (144.0 + p.mu_eff), 1e-15);
  EXPECT_NEAR(p.c_sigma, (p.mu_eff + 2.0) / (n + p.mu_eff + 5.0), 1e-15);
  EXPECT_NEAR(p.d_sigma, 1.0 + p.c_sigma, 1e-15);  // sqrt((mu_eff - 1)/(n + 1)) < 1
  EXPECT_NEAR(p.c_c, (4.0 + p.mu_eff / n) / (n + 4.0 + 2.0 * p.mu_eff / n), 1e-15);
  EXPECT_NEAR(p.chi_n, std::sqrt(10.0) * (1.0 - 1.0 / 40.0 + 1.0 / 2100.0), 1e-15);
  // Negative weights: sum to -min(1 + c1/c_mu, 1 + 2 mu_eff-/(mu_eff + 2), (1 - c1 - c_mu)/(n c_mu)).
  const double alpha = std::min({1.0 + p.c1 / p.c_mu, 1.0 + 2.0 * p.mu_eff_minus / (p.mu_eff + 2.0),
                                 (1.0 - p.c1 - p.c_mu) / (n * p.c_mu)});
  EXPECT_NEAR(p.weights.tail(p.lambda - p.mu).sum(), -alpha, 1e-14);
  for (int i = p.mu; i < p.lambda; ++i) EXPECT_LT(p.weights[i], 0.0);
  EXPECT_NEAR(p.weight_sum, 1.0 - alpha, 1e-14);

  CmaesOptions passive;
  passive.active = false;
  Cmaes classic(Eigen::VectorXd::Zero(n), passive);
  EXPECT_EQ(classic.parameters().weights.tail(5).cwiseAbs().sum(), 0.0);
  EXPECT_NEAR(classic.parameters().weight_sum, 1.0, 1e-15);
}

TEST(Cmaes, EigendecompositionGapIsLambdaOverLearningRatesOverTenN) {
  CmaesOptions o;
  o.population = 100;
  Cmaes cma(Eigen::VectorXd::Zero(1000), o);
  const CmaesParameters& p = cma.parameters();
  EXPECT_DOUBLE_EQ(cma.eigen_gap(), 100.0 / (p.c1 + p.c_mu) / 1000.0 / 10.0);
  EXPECT_NEAR(cma.eigen_gap(), 193.04, 0.01);
  // With lambda > n the gap is capped at 1 / (c1 + c_mu) / 10: C changes by at most ~10% in between.
  o.population = 20;
  Cmaes small(Eigen::VectorXd::Zero(3), o);
  EXPECT_DOUBLE_EQ(small.eigen_gap(), 1.0 / (small.parameters().c1 + small.parameters().c_mu) / 10.0);
  EXPECT_LT(small.eigen_gap(), 1.0);
  o.eigen_gap = 7.0;
  EXPECT_EQ(Cmaes(Eigen::VectorXd::Zero(50), o).eigen_gap(), 7.0);
}

TEST(Cmaes, DecomposesOnlyEveryEigenGapIterations) {
  const int n = 10;
  Cmaes cma(Eigen::VectorXd::Constant(n, 1.0), SeededOptions(1, 0.3));  // gap 2.82: every 3rd iteration
  Sphere f(n);
  Eigen::MatrixXd b_before = cma.eigenvectors();
  for (int t = 1; t <= 30; ++t) {
    cma.Tell(Values(cma.Ask(), f));
    EXPECT_EQ(cma.eigen_count(), t / 3) << "iteration " << t;
    if (t % 3 != 0) {
      EXPECT_TRUE(cma.eigenvectors() == b_before) << "B changed at iteration " << t;
    }
    b_before = cma.eigenvectors();
  }
}

TEST(Cmaes, ConvergesOnSphereInDimension20) {
  const int n = 20;
  Cmaes cma(InitialPoint(2016, n), SeededOptions(2016, 0.5));
  Sphere f(n);
  const RunResult r = RunOn(cma, f, 4'000);
  std::printf("sphere n=20, lambda=12, 4000 evaluations: final loss %.3g\n", r.final_loss);
  // Measured 3.7e-15 from a start at loss ~20; the bound leaves a factor ~300.
  EXPECT_LT(r.final_loss, 1e-12);
}

TEST(Cmaes, ConvergesOnRosenbrockInDimension10) {
  const int n = 10;
  Cmaes cma(InitialPoint(2016, n), SeededOptions(2016, 0.5));
  Rosenbrock f(n);
  const RunResult r = RunOn(cma, f, 6'000);
  std::printf("rosenbrock n=10, lambda=10, 6000 evaluations: final loss %.3g, |x - 1| = %.3g\n", r.final_loss,
              (r.final_x - Eigen::VectorXd::Ones(n)).norm());
  // Measured 7.1e-18 (5000 evaluations: 5e-12, 8000: 2e-29); the bound leaves a factor ~1000.
  EXPECT_LT(r.final_loss, 1e-14);
}

TEST(Cmaes, CovarianceStaysSymmetricPositiveDefinite) {
  const int n = 10;
  Cmaes cma(InitialPoint(7, n), SeededOptions(7, 0.5));
  Rosenbrock f(n);
  double min_ratio = std::numeric_limits<double>::infinity();
  for (int t = 1; t <= 400; ++t) {
    cma.Tell(Values(cma.Ask(), f));
    const Eigen::MatrixXd c = cma.covariance();
    ASSERT_TRUE(c.allFinite()) << "iteration " << t;
    ASSERT_EQ((c - c.transpose()).cwiseAbs().maxCoeff(), 0.0) << "iteration " << t;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c, Eigen::EigenvaluesOnly);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "iteration " << t;
    min_ratio = std::min(min_ratio, es.eigenvalues().minCoeff() / es.eigenvalues().maxCoeff());
    if (cma.eigen_iteration() == t) {  // just decomposed: C = B D^2 B^T with B orthonormal
      const Eigen::MatrixXd& b = cma.eigenvectors();
      const Eigen::VectorXd& d = cma.axis_lengths();
      EXPECT_LT((b.transpose() * b - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12) << "iteration " << t;
      EXPECT_LT((b * d.cwiseAbs2().asDiagonal() * b.transpose() - c).norm() / c.norm(), 1e-12)
          << "iteration " << t;
    }
  }
  std::printf("rosenbrock n=10, 400 iterations: smallest eigenvalue ratio of C %.3g\n", min_ratio);
  EXPECT_LT(min_ratio, 1e-2);  // C did learn an elongated shape on the way
}

// With lambda = 20 at n = 3 the uncapped gap (1.9 iterations) let C change by ~2/3 between decompositions;
// the negative weights, whitened by the stale B and D, then made C indefinite at iteration 6 (condition
// number 68) on |x_0|. Rounding alone makes C indefinite only near condition number 1e16, so the check
// stops at 1e12: up to there the smallest eigenvalue must stay positive.
TEST(Cmaes, DefaultEigenGapKeepsTheCovariancePositiveDefiniteWhenLambdaExceedsN) {
  const FunctionObjective& f = AbsX0();
  CmaesOptions o = SeededOptions(1, 1.0);
  o.population = 20;
  Cmaes cma(Eigen::VectorXd::Zero(3), o);
  double condition = 1.0;
  int t = 0;
  for (; t < 1000 && condition < 1e12; ++t) {
    cma.Tell(Values(cma.Ask(), f));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cma.covariance(), Eigen::EigenvaluesOnly);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0)
        << "iteration " << t + 1 << ", condition before " << condition;
    condition = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
  }
  EXPECT_GE(condition, 1e12) << "the run should have reached a condition number of 1e12 (" << t << ")";
  std::printf("|x_0|, n = 3, lambda = 20: condition number %.3g after %d iterations, C positive definite\n",
              condition, t);
}

// On AbsX0 (seed 1, sigma0 1, lambda 20, a decomposition every iteration) C's condition number about
// doubles every iteration, and past ~1e16 rounding turns C indefinite.

// The condition number after each iteration of an |x_0| run without the stop (entry t: after t iterations).
std::vector<double> AbsX0Conditions(int iterations) {
  Cmaes cma(Eigen::VectorXd::Zero(3), AbsX0Options(0.0));
  std::vector<double> condition = {cma.condition_number()};
  for (int t = 0; t < iterations; ++t) {
    cma.Tell(Values(cma.Ask(), AbsX0()));
    EXPECT_EQ(cma.eigen_iteration(), cma.iteration());  // a decomposition every iteration: D is current
    const Eigen::VectorXd& d = cma.axis_lengths();
    const double ratio = d.maxCoeff() / d.minCoeff();
    EXPECT_EQ(cma.condition_number(), ratio * ratio);
    EXPECT_EQ(cma.StopReason(), "");
    condition.push_back(cma.condition_number());
  }
  return condition;
}

TEST(Cmaes, StopsOnceTheConditionNumberPassesMaxCondition) {
  const std::vector<double> condition = AbsX0Conditions(100);
  EXPECT_EQ(condition[0], 1.0);
  for (const double limit : {1e8, 1e14}) {
    Cmaes cma(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
    const RunResult r = RunOn(cma, AbsX0(), 20 * 1000);
    ASSERT_EQ(r.termination, Termination::kStrategyStopped) << r.message;
    EXPECT_FALSE(IsFailure(r.termination));
    const std::int64_t t = r.iterations;
    std::printf("|x_0|, n = 3, lambda = 20, max_condition %g: stopped after %lld iterations (%s)\n", limit,
                static_cast<long long>(t), r.message.c_str());
    // At the first iteration whose condition number passes the limit, the one of the run without the stop.
    ASSERT_LT(t, static_cast<std::int64_t>(condition.size()));
    EXPECT_GT(condition[t], limit);
    EXPECT_LE(condition[t - 1], limit);
    EXPECT_EQ(cma.condition_number(), condition[t]);
    EXPECT_EQ(r.message, cma.StopReason());
    char text[32];
    std::snprintf(text, sizeof(text), "%.4g", condition[t]);
    EXPECT_EQ(r.message, std::string("Cmaes: condition number of C ") + text + " > max_condition " +
                             Str(limit) + " at iteration " + Str(t));
    EXPECT_EQ(r.evaluations, 20 * t);  // no batch after the stop
  }
  // Measured: 42 iterations with GCC 12 -O3 -march=native (4.2e13 after 41, 1.04e14 after 42). The
  // condition number about doubles per iteration, so another rounding (other FMA use) moves it by one or
  // two; allow 3.
  Cmaes cma(Eigen::VectorXd::Zero(3), AbsX0Options(CmaesOptions{}.max_condition));
  EXPECT_NEAR(static_cast<double>(RunOn(cma, AbsX0(), 20 * 1000).iterations), 42.0, 3.0);
}

TEST(Cmaes, MaxConditionZeroRunsOnToTheBudgetAlongTheSamePath) {
  Cmaes off(Eigen::VectorXd::Zero(3), AbsX0Options(0.0));
  Cmaes on(Eigen::VectorXd::Zero(3), AbsX0Options(1e14));
  const RunResult r_off = RunOn(off, AbsX0(), 20 * 100);
  const RunResult r_on = RunOn(on, AbsX0(), 20 * 100);
  EXPECT_EQ(r_off.termination, Termination::kBudgetExhausted);
  EXPECT_EQ(r_off.iterations, 100);
  EXPECT_GT(off.condition_number(), 1e14);  // past the limit, and on it went
  EXPECT_EQ(off.StopReason(), "");
  // Until the stop, the stop changes nothing.
  ASSERT_EQ(r_on.termination, Termination::kStrategyStopped);
  ASSERT_LT(r_on.history.size(), r_off.history.size());
  for (std::size_t i = 0; i < r_on.history.size(); ++i)
    EXPECT_TRUE(r_on.history[i].SameAs(r_off.history[i])) << "row " << i;
}

TEST(Cmaes, TheStopSurvivesSaveAndLoad) {
  const double limit = 1e14;
  Cmaes straight(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
  Cmaes first(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
  Iterate(first, AbsX0(), 30);
  ASSERT_EQ(first.StopReason(), "");
  nlohmann::json state = SavedState(first);
  // No field of its own: the model is what it was before the stop existed (C, B, D and the counters).
  std::vector<std::string> keys;
  for (const auto& [key, value] : state.at("model").items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"b", "b_is_identity", "c_lower", "d", "eigen_count",
                                            "eigen_iteration"}));
  Cmaes resumed(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
  resumed.LoadState(nlohmann::json::parse(state.dump()));
  SerialEvaluator ev;
  RunOptions run;
  run.max_evaluations = 20 * 1000;
  const RunResult r_straight = Minimize(straight, AbsX0(), ev, run);
  const RunResult r_resumed = Minimize(resumed, AbsX0(), ev, run);
  ASSERT_EQ(r_straight.termination, Termination::kStrategyStopped);
  EXPECT_EQ(r_resumed.termination, Termination::kStrategyStopped);
  EXPECT_EQ(r_resumed.iterations, r_straight.iterations);
  EXPECT_EQ(r_resumed.message, r_straight.message);
  EXPECT_TRUE(r_resumed.final_x == r_straight.final_x);
  // A state saved after the stop loads stopped: Minimize ends at once, without a batch.
  straight.SaveState(&state);
  Cmaes stopped(Eigen::VectorXd::Zero(3), AbsX0Options(limit));
  stopped.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_EQ(stopped.condition_number(), straight.condition_number());
  EXPECT_EQ(stopped.StopReason(), straight.StopReason());
  const RunResult again = Minimize(stopped, AbsX0(), ev, run, &r_straight);
  EXPECT_EQ(again.termination, Termination::kStrategyStopped);
  EXPECT_EQ(again.iterations, r_straight.iterations);
  EXPECT_EQ(again.evaluations, r_straight.evaluations);
  EXPECT_EQ(again.message, r_straight.message);
  // The same state under another limit: the stop is the options' and the state's, not saved.
  Cmaes looser(Eigen::VectorXd::Zero(3), AbsX0Options(0.0));
  looser.LoadState(state);
  EXPECT_EQ(looser.StopReason(), "");
}

TEST(Cmaes, AllNonFiniteValuesLeaveTheDistributionAsItIs) {
  const int n = 5;
  Cmaes cma(InitialPoint(9, n), SeededOptions(9, 0.3));
  Sphere f(n);
  Iterate(cma, f, 4);
  const Eigen::VectorXd mean = cma.current();
  const Eigen::MatrixXd c = cma.covariance();
  const double sigma = cma.sigma();
  cma.Ask();
  cma.Tell(std::vector<double>(cma.parameters().lambda, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(cma.iteration(), 5);
  EXPECT_TRUE(cma.current() == mean);
  EXPECT_TRUE(cma.covariance() == c);
  EXPECT_EQ(cma.sigma(), sigma);
}

TEST(Cmaes, SkipPolicyRunsThroughNanRegions) {
  const int n = 8;
  Cmaes cma(Eigen::VectorXd::Constant(n, 3.0), SeededOptions(11, 0.5));
  // NaN wherever x_0 > 3.5: the driver passes the NaN values on, and the strategy must rank them worst.
  FunctionObjective f(n, [](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return x[0] > 3.5 ? std::numeric_limits<double>::quiet_NaN() : x.squaredNorm();
  });
  SerialEvaluator ev;
  RunOptions run;
  run.max_evaluations = 5'000;
  run.non_finite = NonFinitePolicy::kSkip;
  const RunResult r = Minimize(cma, f, ev, run);
  std::printf("sphere n=8 with a NaN half-space: final loss %.3g\n", r.final_loss);
  EXPECT_EQ(r.termination, Termination::kBudgetExhausted);
  EXPECT_LT(r.final_loss, 1e-30);  // measured 3.8e-37
}

TEST(Cmaes, InvalidOptionsThrowNamingTheField) {
  struct Case {
    const char* field;
    CmaesOptions options;
  };
  std::vector<Case> cases;
  auto add = [&](const char* field, auto set) {
    CmaesOptions o;
    set(o);
    cases.push_back({field, o});
  };
  add("population", [](CmaesOptions& o) { o.population = 1; });
  add("population", [](CmaesOptions& o) { o.population = -4; });
  add("sigma0", [](CmaesOptions& o) { o.sigma0 = -0.1; });
  add("sigma0", [](CmaesOptions& o) { o.sigma0 = std::numeric_limits<double>::quiet_NaN(); });
  add("sigma0", [](CmaesOptions& o) { o.sigma0 = std::numeric_limits<double>::infinity(); });
  add("eigen_gap", [](CmaesOptions& o) { o.eigen_gap = -1.0; });
  add("eigen_gap", [](CmaesOptions& o) { o.eigen_gap = std::numeric_limits<double>::quiet_NaN(); });
  add("threads", [](CmaesOptions& o) { o.threads = 0; });
  add("max_condition", [](CmaesOptions& o) { o.max_condition = -1.0; });
  add("max_condition", [](CmaesOptions& o) { o.max_condition = 0.5; });
  add("max_condition", [](CmaesOptions& o) { o.max_condition = std::numeric_limits<double>::infinity(); });
  add("max_condition", [](CmaesOptions& o) { o.max_condition = std::numeric_limits<double>::quiet_NaN(); });
  for (const Case& c : cases) {
    Refusal why;
    EXPECT_FALSE(c.options.IsValid(&why)) << c.field;
    EXPECT_EQ(why.field, c.field) << why.Text();
    try {
      Cmaes cma(Eigen::VectorXd::Zero(4), c.options);
      ADD_FAILURE() << "no throw for " << c.field;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.type(), "CmaesOptions");
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
  EXPECT_THROW(Cmaes(Eigen::VectorXd(), CmaesOptions{}), std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(3, std::nan("")), CmaesOptions{}), std::invalid_argument);
  EXPECT_TRUE(CmaesOptions{}.IsValid(nullptr));
  CmaesOptions o;
  o.max_condition = -1.0;
  Refusal why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "max_condition", "-1",
                                   "must be a finite number >= 1 (or 0 for no stop)", "cmaes-max-cond"));
  EXPECT_EQ(CmaesOptions{}.max_condition, 1e14);  // pycma's tolconditioncov
  for (const double fine : {0.0, 1.0, 1e14, 1e300}) {
    o.max_condition = fine;
    EXPECT_TRUE(o.IsValid(nullptr)) << fine;
  }
}

TEST(Cmaes, SmallestPopulationsAndDimensionOneWork) {
  for (int n : {1, 3}) {
    for (int lambda : {2, 3}) {
      CmaesOptions o = SeededOptions(4, 0.5);
      o.population = lambda;
      Cmaes cma(Eigen::VectorXd::Constant(n, 2.0), o);
      Sphere f(n);
      const RunResult r = RunOn(cma, f, 1000 * lambda);  // 1000 iterations; (1,2) is slow but gets there
      EXPECT_TRUE(std::isfinite(r.final_loss)) << "n = " << n << ", lambda = " << lambda;
      EXPECT_LT(r.final_loss, 1e-6) << "n = " << n << ", lambda = " << lambda;
      EXPECT_GT(cma.sigma(), 0.0);
    }
  }
}

TEST(Cmaes, AskTellContract) {
  Cmaes cma(Eigen::VectorXd::Zero(4), SeededOptions(1, 0.5));
  EXPECT_THROW(cma.Tell(std::vector<double>(cma.parameters().lambda, 1.0)), std::logic_error);
  const CandidateBatch& a = cma.Ask();
  EXPECT_EQ(a.size(), cma.parameters().lambda);
  EXPECT_EQ(cma.info().num_directions, cma.parameters().lambda);
  EXPECT_EQ(cma.info().sigma, 0.5);
  const Eigen::MatrixXd first = [&] {
    Eigen::MatrixXd x(4, a.size());
    for (int j = 0; j < a.size(); ++j) a.Point(j, x.col(j));
    return x;
  }();
  const CandidateBatch& b = cma.Ask();  // asking again gives the same candidates
  for (int j = 0; j < b.size(); ++j) {
    Eigen::VectorXd x(4);
    b.Point(j, x);
    EXPECT_TRUE(x == first.col(j));
  }
  EXPECT_THROW(cma.Tell(std::vector<double>(3, 1.0)), std::invalid_argument);
}

TEST(Cmaes, SameSeedGivesTheSameHistory) {
  const int n = 12;
  Rosenbrock f(n);
  Cmaes a(InitialPoint(42, n), SeededOptions(42, 0.4));
  Cmaes b(InitialPoint(42, n), SeededOptions(42, 0.4));
  Cmaes c(InitialPoint(42, n), SeededOptions(43, 0.4));
  const RunResult ra = RunOn(a, f, 3'000), rb = RunOn(b, f, 3'000), rc = RunOn(c, f, 3'000);
  ExpectSameHistory(ra, rb);
  EXPECT_TRUE(ra.final_x == rb.final_x);
  EXPECT_TRUE(a.covariance() == b.covariance());
  EXPECT_FALSE(ra.final_x == rc.final_x);
}

TEST(Cmaes, ThreadsDoNotChangeTheHistory) {
  const int n = 300;  // two row blocks of B D and five panels of C
  Sphere f(n);
  CmaesOptions o = SeededOptions(8, 0.5);
  o.eigen_gap = 4.0;
  Cmaes one(InitialPoint(8, n), o);
  o.threads = 2;
  Cmaes two(InitialPoint(8, n), o);
  ExpectSameCandidatesFor(one, two, f, 12);
  EXPECT_EQ(one.eigen_count(), 3);
  ExpectSameBaseState(one, two);
  EXPECT_TRUE(one.covariance() == two.covariance());
}

TEST(Cmaes, SaveAndLoadMidRunContinuesBitIdentically) {
  const int n = 8;
  Rosenbrock f(n);
  const CmaesOptions o = SeededOptions(77, 0.4);
  Cmaes straight(InitialPoint(77, n), o);
  Cmaes first(InitialPoint(77, n), o);
  // At least 14 iterations, stopping between two decompositions.
  while (first.iteration() < 14 || first.eigen_iteration() == first.iteration()) {
    straight.Tell(Values(straight.Ask(), f));
    first.Tell(Values(first.Ask(), f));
  }
  ASSERT_GT(first.eigen_count(), 0);
  ASSERT_NE(first.eigen_iteration(), first.iteration());  // mid-gap: B and D are stale, C is not
  Cmaes resumed(Eigen::VectorXd::Zero(n), o);
  resumed.LoadState(nlohmann::json::parse(SavedState(first).dump()));
  ExpectSameBaseState(straight, resumed);
  ExpectSameCandidatesFor(straight, resumed, f, 40);
  ExpectSameBaseState(straight, resumed);
  EXPECT_TRUE(straight.covariance() == resumed.covariance());
  EXPECT_TRUE(straight.eigenvectors() == resumed.eigenvectors());
  EXPECT_EQ(straight.eigen_count(), resumed.eigen_count());
}

TEST(Cmaes, LoadStateRejectsAnotherRun) {
  nlohmann::json state = SavedState(Cmaes(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5)));
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Zero(5), SeededOptions(2, 0.5)).LoadState(state),
               std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Zero(6), SeededOptions(1, 0.5)).LoadState(state),
               std::invalid_argument);
  CmaesOptions bigger = SeededOptions(1, 0.5);
  bigger.population = 20;
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Zero(5), bigger).LoadState(state), std::invalid_argument);
  state["mean"] = std::vector<double>(4, 0.0);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5)).LoadState(state),
               std::invalid_argument);
}

// A state edited by hand to hold a value no run produces is refused naming the field and value, and the
// strategy stays as it was; an infinite sigma, which a run on an objective unbounded below reaches, loads.
// A run of 30 iterations on the 5-dimensional Sphere, its model decomposed more than once, for the LoadState
// tests to edit the state of.
std::unique_ptr<Cmaes> SphereRunOfThirtyIterations() {
  auto a = std::make_unique<Cmaes>(InitialPoint(3, 5), SeededOptions(1, 0.5));
  Iterate(*a, Sphere(5), 30);
  EXPECT_GT(a->eigen_count(), 1);
  return a;
}

TEST(Cmaes, LoadStateRefusesValuesNoRunProduces) {
  const nlohmann::json saved = SavedState(*SphereRunOfThirtyIterations());
  Cmaes b(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5));
  Iterate(b, Sphere(5), 2);  // differs from the saved state
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefusedAndKept(b, Edited(saved, "/iteration", -5), "Cmaes: saved iteration = -5 must be >= 0");
  ExpectRefusedAndKept(
      b, Edited(saved, "/population", 1e300),
      "Cmaes: malformed state ([json.exception.type_error.302] type must be an integer in [");
  ExpectRefusedAndKept(b, Edited(saved, "/model/eigen_count", nan), "type must be an integer in [");
  ExpectRefusedAndKept(b, Edited(saved, "/sigma", 0.0), "Cmaes: saved sigma = 0 must be > 0");
  ExpectRefusedAndKept(b, Edited(saved, "/sigma", -0.25), "Cmaes: saved sigma = -0.25 must be > 0");
  ExpectRefusedAndKept(b, Edited(saved, "/sigma", nan), "Cmaes: saved sigma = nan must be > 0");
  ExpectRefusedAndKept(b, Edited(saved, "/model/d/1", -1.0),
                       "Cmaes: saved d[1] = -1 must be a finite number >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/model/d/4", nan), "Cmaes: saved d[4] = nan");
  ExpectRefusedAndKept(b, Edited(saved, "/model/eigen_iteration", -1),
                       "Cmaes: saved eigen_iteration = -1 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/model/eigen_count", -2),
                       "Cmaes: saved eigen_count = -2 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/p_c", std::vector<double>(6, 0.0)),
                       "Cmaes: state field 'p_c' has 6 entries, expected 5");
  b.LoadState(Edited(saved, "/sigma", std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(std::isinf(b.sigma()));
  b.LoadState(SavedState(Cmaes(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5))));  // iteration 0, C = I
  EXPECT_EQ(b.iteration(), 0);
}

// The paths, B and the eigendecomposition counters edited to values no run produces are refused naming the
// field and value, the strategy left as it was. C's entries and the mean are not checked (a run reaches a
// negative diagonal, infinite entries and a NaN mean), nor their sizes beyond what the format fixes.
TEST(Cmaes, LoadStateRefusesModelValuesNoRunProduces) {
  const auto a = SphereRunOfThirtyIterations();
  const nlohmann::json saved = SavedState(*a);
  Cmaes b(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5));
  Iterate(b, Sphere(5), 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ExpectRefusedAndKept(
      b, Edited(saved, "/p_sigma/2", nan),
      "Cmaes: saved p_sigma[2] = nan must be finite (a decayed sum of finite whitened samples)");
  ExpectRefusedAndKept(b, Edited(saved, "/p_sigma/0", -inf), "Cmaes: saved p_sigma[0] = -inf must be finite");
  ExpectRefusedAndKept(b, Edited(saved, "/p_c/1", nan), "Cmaes: saved p_c[1] = nan must be finite");
  ExpectRefusedAndKept(b, Edited(saved, "/p_c/4", inf), "Cmaes: saved p_c[4] = inf must be finite");
  ExpectRefusedAndKept(b, Edited(saved, "/model/b/7", nan), "Cmaes: saved b(2, 1) = nan must be finite");
  ExpectRefusedAndKept(b, Edited(saved, "/model/b/0", 3.0), "Cmaes: saved b column 0 has norm");
  ExpectRefusedAndKept(b, Edited(saved, "/model/c_lower", std::vector<double>(14, 1.0)),
                       "Cmaes: state field 'c_lower' has 14 entries, expected 15");
  ExpectRefusedAndKept(b, Edited(saved, "/model/b", std::vector<double>(20, 0.0)),
                       "Cmaes: state field 'b' has 20 entries, expected 25");
  ExpectRefusedAndKept(b, Edited(saved, "/model/eigen_iteration", 31),
                       "Cmaes: saved eigen_iteration = 31 must be <= iteration = 30");
  const std::int64_t last = a->eigen_iteration();
  ExpectRefusedAndKept(
      b, Edited(saved, "/model/eigen_count", last + 1),
      "Cmaes: saved eigen_count = " + Str(last + 1) + " must be <= eigen_iteration = " + Str(last));
  ExpectRefusedAndKept(b, Edited(saved, "/model/b_is_identity", true),
                       "Cmaes: saved b_is_identity = true with eigen_count = " + Str(a->eigen_count()));
  const nlohmann::json start = SavedState(Cmaes(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5)));
  std::vector<double> identity(25, 0.0);
  for (int i = 0; i < 5; ++i) identity[6 * i] = 1.0;
  ExpectRefusedAndKept(b, Edited(Edited(start, "/model/b_is_identity", false), "/model/b", identity),
                       "Cmaes: saved b_is_identity = false with eigen_count = 0");
  ExpectRefusedAndKept(b, Edited(start, "/model/d/3", 0.5),
                       "Cmaes: saved d[3] = 0.5 must be 1 before the first decomposition");

  // Reachable, so loaded: a negative or infinite entry of C, NaN in C after inf - inf, a NaN or infinite
  // mean.
  for (const auto& [pointer, value] : std::vector<std::pair<std::string, double>>{{"/model/c_lower/0", -1.0},
                                                                                  {"/model/c_lower/3", inf},
                                                                                  {"/model/c_lower/7", nan},
                                                                                  {"/mean/1", nan},
                                                                                  {"/mean/2", -inf}}) {
    b.LoadState(Edited(saved, pointer, value));
    nlohmann::json back;
    b.SaveState(&back);
    EXPECT_EQ(nlohmann::json::to_cbor(back), nlohmann::json::to_cbor(Edited(saved, pointer, value)))
        << pointer;
  }
}

// Active CMA-ES scales its negative weights by a B and D up to eigen_gap iterations old, and on f = |x_0| in
// dimension 3 (two flat directions) that makes C indefinite within 200 iterations; C then grows until it
// overflows (after about 53000 iterations, 0.3 s). Such states are saved as they are and must load again, and
// continue bit for bit.
TEST(Cmaes, CovarianceTurnsIndefiniteThenInfiniteOnAPlainObjectiveAndTheStateLoads) {
  const FunctionObjective& f = AbsX0();
  Cmaes a(Eigen::VectorXd::Zero(3), SeededOptions(1, 1.0));
  auto expect_loads_and_continues = [&] {
    Cmaes b(Eigen::VectorXd::Zero(3), SeededOptions(1, 1.0));
    b.LoadState(nlohmann::json::from_cbor(nlohmann::json::to_cbor(SavedState(a))));
    ExpectSameCandidatesFor(a, b, f, 20);
    ExpectSameBaseState(a, b);
  };
  while (a.iteration() < 1000 && !(a.covariance().diagonal().minCoeff() < 0.0)) a.Tell(Values(a.Ask(), f));
  ASSERT_LT(a.covariance().diagonal().minCoeff(), 0.0);
  std::printf("f = |x_0|, n = 3: C has a negative diagonal entry after %lld iterations\n",
              static_cast<long long>(a.iteration()));
  expect_loads_and_continues();
  while (a.iteration() < 100000 && a.covariance().allFinite()) a.Tell(Values(a.Ask(), f));
  ASSERT_FALSE(a.covariance().allFinite());
  std::printf("f = |x_0|, n = 3: C has an infinite entry after %lld iterations\n",
              static_cast<long long>(a.iteration()));
  expect_loads_and_continues();
}

// An objective unbounded below drives sigma to +inf within a few thousand iterations; the state is saved
// as it is and must load again (resuming a run that ended so must not fail).
TEST(Cmaes, StepSizeOverflowsOnAnUnboundedObjectiveAndTheStateLoads) {
  const FunctionObjective f = LinearObjective(3);
  Cmaes a(Eigen::VectorXd::Zero(3), SeededOptions(2, 1.0));
  for (int t = 0; t < 100000 && std::isfinite(a.sigma()); ++t) a.Tell(Values(a.Ask(), f));
  ASSERT_TRUE(std::isinf(a.sigma()));
  Cmaes b(Eigen::VectorXd::Zero(3), SeededOptions(2, 1.0));
  b.LoadState(nlohmann::json::from_cbor(nlohmann::json::to_cbor(SavedState(a))));
  EXPECT_EQ(b.iteration(), a.iteration());
}

// A state that fails half-way (its model is malformed after the mean was read) leaves the strategy as it
// was, and the json exception comes out as an invalid_argument.
TEST(Cmaes, FailedLoadStateLeavesTheStrategyAsItWas) {
  const Sphere f(5);
  Cmaes a(InitialPoint(3, 5), SeededOptions(1, 0.5));
  Iterate(a, f, 5);
  nlohmann::json state = SavedState(a), before, after;
  state["model"] = nlohmann::json::object();
  Cmaes b(Eigen::VectorXd::Zero(5), SeededOptions(1, 0.5));
  b.SaveState(&before);
  EXPECT_THROW(b.LoadState(state), std::invalid_argument);
  b.SaveState(&after);
  EXPECT_EQ(after.dump(), before.dump());
}

}  // namespace
}  // namespace sges
