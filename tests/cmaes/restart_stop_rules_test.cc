// Tests of RestartStopRules: each of Hansen's (2009) termination criteria fires at its threshold and not
// before, and the histories survive Save and Load.
#include "sges/cmaes/restart_stop_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sges {
namespace {

// A run at the origin with C = I, sigma = sigma0 = 1 and p_c = 0: none of the model's rules holds.
struct FakeRun {
  Eigen::VectorXd mean, p_c;
  CmaesRunView view;
  explicit FakeRun(int n) : mean(Eigen::VectorXd::Zero(n)), p_c(Eigen::VectorXd::Zero(n)) {
    view.mean = &mean;
    view.sigma = 1.0;
    view.p_c = &p_c;
    view.variances = Eigen::VectorXd::Ones(n);
    view.axis_lengths = Eigen::VectorXd::Ones(n);
  }
};

// lambda distinct values starting at best: equalfunvals never holds.
std::vector<double> Population(int lambda, double best) {
  std::vector<double> v(static_cast<size_t>(lambda));
  for (int i = 0; i < lambda; ++i) v[i] = best + i;
  return v;
}

// Records values t(i) for i = 0, 1, ... until a rule holds (at most limit); returns the iteration count and
// writes the reason.
template <class Values>
std::int64_t RunUntilStop(RestartStopRules* rules, const FakeRun& run, Values values, std::int64_t limit,
                          std::string* reason) {
  for (std::int64_t t = 0; t < limit; ++t) {
    rules->Record(values(t));
    *reason = rules->Reason(run.view);
    if (!reason->empty()) return rules->iterations();
  }
  return -1;
}

TEST(RestartStopRules, ConstantsFollowHansen2009) {
  RestartStopRules rules(10, 10, 2.0);
  EXPECT_DOUBLE_EQ(rules.max_iterations(), 100.0 + 50.0 * 169.0 / std::sqrt(10.0));
  EXPECT_EQ(rules.history_length(), 10 + 30);
  EXPECT_EQ(rules.equal_rank(), 3);               // ceil(0.1 + 10 / 4)
  EXPECT_EQ(rules.stagnation_window(0), 150);     // 120 + 30 n / lambda
  EXPECT_EQ(rules.stagnation_window(1000), 200);  // 20% of 1000
  EXPECT_EQ(rules.stagnation_window(1'000'000), 20000);
}

TEST(RestartStopRules, MaxIterFiresAtItsLimit) {
  const int n = 2, lambda = 400;  // 100 + 50 * 25 / 20 = 162.5
  RestartStopRules rules(n, lambda, 1.0);
  FakeRun run(n);
  std::string reason;
  // Improving values: no rule on the values holds.
  const auto t = RunUntilStop(
      &rules, run, [&](std::int64_t i) { return Population(lambda, -1.0 * i); }, 1000, &reason);
  EXPECT_EQ(t, 163);
  EXPECT_EQ(reason.rfind("maxiter: 163 iterations >= ", 0), 0u) << reason;
}

TEST(RestartStopRules, TolHistFunFiresOnceTheBestValuesOfTheHistorySpanLessThan1e12) {
  const int n = 3, lambda = 9;  // history 10 + 10 = 20
  RestartStopRules rules(n, lambda, 1.0);
  FakeRun run(n);
  std::string reason;
  // The best improves by 1 for 30 iterations, then by 1e-14 per iteration: the last 20 span < 1e-12 at the
  // 20th iteration after the 30th (whose best is 1e-14 * 19 from the newest).
  const auto best = [](std::int64_t i) { return i < 30 ? -1.0 * i : -29.0 - 1e-14 * (i - 29); };
  const auto t = RunUntilStop(
      &rules, run, [&](std::int64_t i) { return Population(lambda, best(i)); }, 500, &reason);
  EXPECT_EQ(t, 30 + 19);
  EXPECT_EQ(reason.rfind("tolhistfun: the best values of the last 20 iterations span ", 0), 0u) << reason;
}

TEST(RestartStopRules, EqualFunValsFiresWhenMoreThanAThirdOfTheLastNIterationsWereFlat) {
  const int n = 9, lambda = 8;  // k = ceil(0.1 + 2) = 3
  RestartStopRules rules(n, lambda, 1.0);
  FakeRun run(n);
  std::string reason;
  // Every third iteration has its three best equal: 3 of 9 is not more than a third; a fourth one is.
  const auto values = [&](std::int64_t i) {
    std::vector<double> v = Population(lambda, -1.0 * i);
    if (i % 3 == 0 || i == 10) v[1] = v[2] = v[0];
    return v;
  };
  const auto t = RunUntilStop(&rules, run, values, 500, &reason);
  EXPECT_EQ(t, 11);  // iterations 3..11 hold flat ones at 3, 6, 9 and 10 (indices from 0)
  EXPECT_EQ(reason.rfind(
                "equalfunvals: in 4 of the last 9 iterations the best value equalled the one of rank 3", 0),
            0u)
      << reason;
}

TEST(RestartStopRules, TolXAndTolUpSigmaReadTheModel) {
  const int n = 3, lambda = 6;
  RestartStopRules rules(n, lambda, 2.0);
  FakeRun run(n);
  rules.Record(Population(lambda, 0.0));
  EXPECT_EQ(rules.Reason(run.view), "");
  // tolx: sigma max(|p_c,i|, sqrt(C_ii)) < 1e-12 sigma0 in every coordinate.
  run.view.sigma = 1e-13;
  run.p_c[1] = 25.0;  // 2.5e-12 in coordinate 1: not yet
  EXPECT_EQ(rules.Reason(run.view), "");
  run.p_c[1] = 15.0;  // 1.5e-12 < 1e-12 sigma0 = 2e-12: every coordinate below
  EXPECT_EQ(rules.Reason(run.view).rfind("tolx: ", 0), 0u) << rules.Reason(run.view);
  // tolupsigma: sigma / sigma0 > 1e20 max D.
  run.p_c[1] = 0.0;
  run.view.sigma = 2.0 * 1e20 * 3.0;
  run.view.axis_lengths[2] = 3.0;
  EXPECT_EQ(rules.Reason(run.view), "");  // = 1e20 max D, not above
  run.view.sigma = 2.0 * 1e20 * 3.0 * 1.001;
  EXPECT_EQ(rules.Reason(run.view).rfind("tolupsigma: sigma / sigma0 = ", 0), 0u) << rules.Reason(run.view);
}

TEST(RestartStopRules, NoEffectAxisAndCoordCompareTheMeanWithAStepAdded) {
  const int n = 2, lambda = 6;
  RestartStopRules rules(n, lambda, 1.0);
  FakeRun run(n);
  rules.Record(Population(lambda, 0.0));  // t = 1: the axis is 1 % 2 = 1
  run.mean << 1.0, 1e17;                  // 0.2 sigma added to 1e17 is lost; 0.1 sigma on axis 1 too
  EXPECT_EQ(rules.Reason(run.view), "noeffectaxis: m + 0.1 sigma D_i b_i equals m for the axis i = 1");
  Eigen::MatrixXd b(2, 2);
  b << 0.6, -0.8, 0.8, 0.6;  // axis 1 moves coordinate 0 as well: an effect
  run.view.axes = &b;
  EXPECT_EQ(rules.Reason(run.view), "noeffectcoord: m_i + 0.2 sigma sqrt(C_ii) equals m_i for i = 1");
  run.mean[1] = 1e15;
  EXPECT_EQ(rules.Reason(run.view), "");
}

TEST(RestartStopRules, StagnationFiresWhenTheLatestMediansAreNoBetter) {
  const int n = 3, lambda = 9;  // the window: at least 120 + 10 = 130 iterations
  FakeRun run(n);
  std::string reason;
  // Values that worsen slowly (by more than tolhistfun's span): stagnation at the first full window.
  RestartStopRules worse(n, lambda, 1.0);
  EXPECT_EQ(RunUntilStop(
                &worse, run, [&](std::int64_t i) { return Population(lambda, 1e-3 * i); }, 5000, &reason),
            130);
  EXPECT_EQ(reason.rfind("stagnation: over the last 130 iterations", 0), 0u) << reason;
  // Values that improve never stagnate: maxiter ends the run.
  RestartStopRules better(n, lambda, 1.0);
  RunUntilStop(
      &better, run, [&](std::int64_t i) { return Population(lambda, -1e-3 * i); }, 5000, &reason);
  EXPECT_EQ(reason.rfind("maxiter: ", 0), 0u) << reason;
  // Non-finite values are recorded as +inf: all-inf populations stagnate too (and are flat).
  RestartStopRules flat(n, lambda, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RunUntilStop(
      &flat, run, [&](std::int64_t) { return std::vector<double>(lambda, nan); }, 5000, &reason);
  EXPECT_EQ(reason.rfind("equalfunvals: ", 0), 0u) << reason;
}

TEST(RestartStopRules, SaveAndLoadKeepTheHistoriesThroughJsonText) {
  const int n = 3, lambda = 9;
  FakeRun run(n);
  RestartStopRules a(n, lambda, 1.0), b(n, lambda, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (int t = 0; t < 100; ++t) {
    std::vector<double> v = Population(lambda, 1e-3 * t);
    if (t % 10 == 0) std::fill(v.begin() + 2, v.end(), inf);  // a +inf median, null in JSON text
    a.Record(v);
  }
  nlohmann::json state;
  a.Save(&state);
  b.Load(nlohmann::json::parse(state.dump()), 100);
  nlohmann::json again;
  b.Save(&again);
  EXPECT_EQ(nlohmann::json::to_cbor(again), nlohmann::json::to_cbor(state));
  std::string ra, rb;
  for (int t = 100; t < 200 && ra.empty(); ++t) {
    a.Record(Population(lambda, 1e-3 * t));
    b.Record(Population(lambda, 1e-3 * t));
    ra = a.Reason(run.view);
    rb = b.Reason(run.view);
    ASSERT_EQ(ra, rb) << t;
  }
  EXPECT_EQ(ra.rfind("stagnation: ", 0), 0u) << ra;
  // Refused: another iteration count, a history of another length, a best worse than its median.
  RestartStopRules c(n, lambda, 1.0);
  EXPECT_THROW(c.Load(state, 99), std::invalid_argument);
  nlohmann::json shorter = state;
  shorter["best"].erase(0);
  EXPECT_THROW(c.Load(shorter, 100), std::invalid_argument);
  nlohmann::json worse = state;
  worse["best"][5] = 1e9;
  EXPECT_THROW(c.Load(worse, 100), std::invalid_argument);
  nlohmann::json flag = state;
  flag["equal"][0] = 2;
  EXPECT_THROW(c.Load(flag, 100), std::invalid_argument);
  EXPECT_EQ(c.iterations(), 0);
}

}  // namespace
}  // namespace sges
