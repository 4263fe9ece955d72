#include "sges/es/decayed_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "edited_state.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

// Estimates with a slowly turning mean direction plus noise, as ES estimates look.
Eigen::VectorXd Estimate(int n, int t) {
  return InitialPoint(1, n) * (1.0 + 0.01 * t) + 0.3 * InitialPoint(1000 + t, n);
}

TEST(DecayedCovariance, EqualsTheDenseRecursionWithoutTruncation) {
  const int n = 12;
  const double decay = 0.9;
  DecayedCovariance c(n, decay, 0.0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int t = 0; t < 60; ++t) {
    const Eigen::VectorXd g = Estimate(n, t);
    c.Push(g);
    dense = decay * dense + (1 - decay) * g * g.transpose();
    ASSERT_TRUE(c.healthy());
  }
  EXPECT_LT((c.ToDense() - dense).norm(), 1e-12 * dense.norm());
  EXPECT_NEAR(c.trace(), dense.trace(), 1e-12 * dense.trace());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense);
  ASSERT_EQ(c.rank(), n);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(c.eigenvalues()(i), eig.eigenvalues()(i), 1e-12 * dense.norm());
  const Eigen::MatrixXd u = c.TopEigenvectors(n);
  EXPECT_LT((u.transpose() * u - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12);
}

// With truncation t the dropped mass stays within t of the trace, bounds the trace-norm error, and the
// rank stays near k ln(1/t) (k = 20, t = 1e-3: about 140) while 400 estimates are pushed at n = 300.
TEST(DecayedCovariance, TruncationKeepsTheErrorWithinItsBudget) {
  const int n = 300;
  const double decay = 0.95;
  DecayedCovariance c(n, decay, 1e-3);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int t = 0; t < 400; ++t) {
    const Eigen::VectorXd g = Estimate(n, t);
    c.Push(g);
    dense = decay * dense + (1 - decay) * g * g.transpose();
    ASSERT_LE(c.dropped(), 1e-3 * c.trace() * (1 + 1e-12));
    ASSERT_LE(c.stored_columns(), 2 * c.rank() + 17);
  }
  EXPECT_LT(c.rank(), 200);
  EXPECT_GT(c.dropped(), 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> err(dense - c.ToDense());
  EXPECT_LE(err.eigenvalues().cwiseAbs().sum(), c.dropped() * (1 + 1e-6) + 1e-9 * dense.trace());
  // Cumulative explained-variance fractions within the budget of the exact ones.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> exact(dense);
  double exact_sum = 0.0, kept_sum = 0.0;
  for (int j = 0; j < c.rank(); ++j) {
    exact_sum += exact.eigenvalues()(n - 1 - j);
    kept_sum += c.eigenvalues()(c.rank() - 1 - j);
    EXPECT_NEAR(kept_sum / c.trace(), exact_sum / dense.trace(), 1e-3 + 1e-9) << "j = " << j;
  }
  EXPECT_NEAR(c.trace(), dense.trace(), 1e-10 * dense.trace());
}

TEST(DecayedCovariance, SaveLoadContinuesBitIdentically) {
  const int n = 40;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  for (int t = 0; t < 50; ++t) a.Push(Estimate(n, t));
  nlohmann::json state;
  a.SaveState(&state);
  b.LoadState(nlohmann::json::parse(state.dump()));
  for (int t = 50; t < 80; ++t) {
    a.Push(Estimate(n, t));
    b.Push(Estimate(n, t));
  }
  EXPECT_EQ(a.eigenvalues(), b.eigenvalues());
  EXPECT_EQ(a.ToDense(), b.ToDense());
  DecayedCovariance other(n, 0.8, 1e-3);
  EXPECT_THROW(other.LoadState(state), std::invalid_argument);
}

TEST(DecayedCovariance, LoadStateRefusesANegativePushCount) {
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  for (int t = 0; t < 5; ++t) a.Push(Estimate(n, t));
  b.Push(Estimate(n, 9));
  nlohmann::json saved;
  a.SaveState(&saved);
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/pushes", -1),
                                "DecayedCovariance: saved pushes = -1 must be >= 0");
}

// Sums of squares and of dropped eigenvalues are never negative, and a push adds at most one column to B:
// a state edited otherwise is refused naming the field, the covariance left as it was. A state saved before
// the first push still loads.
TEST(DecayedCovariance, LoadStateRefusesSumsAndColumnCountsNoRunProduces) {
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  for (int t = 0; t < 5; ++t) a.Push(Estimate(n, t));
  b.Push(Estimate(n, 9));
  nlohmann::json saved;
  a.SaveState(&saved);
  ASSERT_EQ(a.stored_columns(), 5);
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/pushes", 4),
                                "DecayedCovariance: saved stored_columns = 5 must be <= pushes = 4");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/trace", -1.0),
                                "DecayedCovariance: saved trace = -1 must be >= 0");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/dropped", -0.5),
                                "DecayedCovariance: saved dropped = -0.5 must be >= 0");
  b.LoadState(testing::Edited(saved, "/pushes", 5000));  // more pushes than columns: zero estimates
  EXPECT_EQ(b.pushes(), 5000);
  DecayedCovariance fresh(n, 0.9, 1e-3);
  nlohmann::json start;
  fresh.SaveState(&start);
  b.LoadState(start);
  EXPECT_EQ(b.rank(), 0);
}

// A field that fails to parse after the factors were read (the old code had already assigned them) leaves
// the covariance as it was, and comes out as an invalid_argument, not a json exception, also when the
// covariance is loaded on its own (not through GradientEs::LoadState, which restores on failure).
TEST(DecayedCovariance, LoadStateIsAllOrNothing) {
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  for (int t = 0; t < 6; ++t) a.Push(Estimate(n, t));
  b.Push(Estimate(n, 9));
  nlohmann::json saved;
  a.SaveState(&saved);
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/healthy", "yes"),
                                "DecayedCovariance: malformed state");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/trace", "big"),
                                "DecayedCovariance: malformed state");
  nlohmann::json no_dropped = saved;
  no_dropped.erase("dropped");
  testing::ExpectRefusedAndKept(b, no_dropped, "DecayedCovariance: malformed state");
}

TEST(DecayedCovariance, ChecksItsInput) {
  EXPECT_THROW(DecayedCovariance(0, 0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(DecayedCovariance(3, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(DecayedCovariance(3, 0.9, -1.0), std::invalid_argument);
  DecayedCovariance c(3, 0.9, 0.0);
  EXPECT_THROW(c.Push(Eigen::VectorXd::Ones(4)), std::invalid_argument);
  EXPECT_THROW(c.Push(Eigen::VectorXd::Constant(3, NAN)), std::invalid_argument);
  c.Push(Eigen::VectorXd::Zero(3));  // only decays
  EXPECT_EQ(c.rank(), 0);
  EXPECT_EQ(c.ComponentsFor(0.995), 0);
}

}  // namespace
}  // namespace sges
