#include "sges/es/decayed_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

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

// A copy (its eigen-solver's storage included) goes on as the original would, apart from it.
TEST(DecayedCovariance, ACopyContinuesBitIdenticallyAndApart) {
  const int n = 30;
  DecayedCovariance a(n, 0.9, 1e-3);
  for (int t = 0; t < 40; ++t) a.Push(Estimate(n, t));
  DecayedCovariance copied(a);
  DecayedCovariance assigned(5, 0.5, 0.0);
  assigned = a;
  DecayedCovariance temporary(a);
  DecayedCovariance moved(std::move(temporary));
  for (int t = 40; t < 60; ++t) {
    a.Push(Estimate(n, t));
    copied.Push(Estimate(n, t));
    assigned.Push(Estimate(n, t));
    moved.Push(Estimate(n, t));
  }
  EXPECT_EQ(copied.ToDense(), a.ToDense());
  EXPECT_EQ(assigned.ToDense(), a.ToDense());
  EXPECT_EQ(moved.ToDense(), a.ToDense());
  const Eigen::MatrixXd before = a.ToDense();
  copied.Push(Estimate(n, 99));
  EXPECT_EQ(a.ToDense(), before);
  EXPECT_NE(copied.ToDense(), before);
}

TEST(DecayedCovariance, LoadStateRefusesANegativePushCount) {
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  nlohmann::json saved = testing::SavedAfterPushes(5, a, b, [n](int t) { return Estimate(n, t); });
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/pushes", -1),
                                "DecayedCovariance: saved pushes = -1 must be >= 0");
}

// Sums of squares and of dropped eigenvalues are never negative, and a push adds at most one column to B:
// a state edited otherwise is refused naming the field, the covariance left as it was. A state saved before
// the first push still loads.
TEST(DecayedCovariance, LoadStateRefusesSumsAndColumnCountsNoRunProduces) {
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  nlohmann::json saved = testing::SavedAfterPushes(5, a, b, [n](int t) { return Estimate(n, t); });
  ASSERT_EQ(a.stored_columns(), 5);
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/pushes", 4),
                                "DecayedCovariance: saved stored_columns = 5 must be <= pushes = 4");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/trace", -1.0),
                                "DecayedCovariance: saved trace = -1 must be >= 0");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/dropped", -0.5),
                                "DecayedCovariance: saved dropped = -0.5 must be >= 0");
  // Found by fuzz/state_fuzz.cc: a NaN in B was loaded, and every later direction was NaN.
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/basis/17", kNan),
                                "DecayedCovariance: saved basis[17] = nan must be finite");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/rotation/3", -INFINITY),
                                "DecayedCovariance: saved rotation[3] = -inf must be finite");
  // And a finite entry that leaves R not orthonormal: the first push after loading it made a state of more
  // eigenvalues than B has columns, which LoadState then refused.
  const double r3 = saved.at("rotation").at(3).get<double>();
  testing::ExpectRefusedAndKept(
      b, testing::Edited(saved, "/rotation/3", r3 + 0.5),
      "DecayedCovariance: saved rotation is not orthonormal (largest |Q^T Q - I| entry");
  const double b7 = saved.at("basis").at(7).get<double>();
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/basis/7", b7 * (1 + 1e-5)),
                                "DecayedCovariance: saved basis is not orthonormal");
  b.LoadState(testing::Edited(saved, "/basis/7", b7 * (1 + 1e-9)));  // within rounding's reach: loads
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
  nlohmann::json saved = testing::SavedAfterPushes(6, a, b, [n](int t) { return Estimate(n, t); });
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/healthy", "yes"),
                                "DecayedCovariance: malformed state");
  testing::ExpectRefusedAndKept(b, testing::Edited(saved, "/trace", "big"),
                                "DecayedCovariance: malformed state");
  nlohmann::json no_dropped = saved;
  no_dropped.erase("dropped");
  testing::ExpectRefusedAndKept(b, no_dropped, "DecayedCovariance: malformed state");
}

Eigen::VectorXd TimesPowerOfTwo(const Eigen::VectorXd& v, int e) {
  return v.unaryExpr([e](double x) { return std::ldexp(x, e); });
}

// Estimates of norm ~2^700 or ~2^-700 have squared norms outside double's range (the trace and the
// eigenvalues were inf or 0, and the rank 0); kept scaled by a power of two they give the eigenvectors,
// component counts and coordinates of the same estimates at norm ~1, bit for bit.
TEST(DecayedCovariance, ExtremeScalesGiveTheSameEigenvectorsBitForBit) {
  const int n = 40;
  for (const int e : {700, -700}) {
    DecayedCovariance plain(n, 0.9, 1e-3, 3), scaled(n, 0.9, 1e-3, 3);
    for (int t = 0; t < 60; ++t) {
      plain.Push(Estimate(n, t));
      scaled.Push(TimesPowerOfTwo(Estimate(n, t), e));
    }
    ASSERT_TRUE(scaled.healthy()) << e;
    EXPECT_EQ(plain.exponent(), 0);
    EXPECT_NE(scaled.exponent(), 0) << e;
    ASSERT_GT(plain.rank(), 10);
    ASSERT_EQ(scaled.rank(), plain.rank()) << e;
    EXPECT_EQ(scaled.stored_columns(), plain.stored_columns()) << e;
    for (const double threshold : {0.5, 0.9, 0.995, 1.0})
      EXPECT_EQ(scaled.ComponentsFor(threshold), plain.ComponentsFor(threshold)) << e << " " << threshold;
    const int r = plain.rank();
    EXPECT_EQ(scaled.TopEigenvectors(r), plain.TopEigenvectors(r)) << e;
    const Eigen::MatrixXd v = Eigen::Map<const Eigen::MatrixXd>(InitialPoint(99, 3 * n).data(), n, 3);
    Eigen::MatrixXd a, b;
    plain.TopCoordinates(r, v, &a);
    scaled.TopCoordinates(r, v, &b);
    EXPECT_EQ(a, b) << e;
    // The sums of squares are the plain ones times 4^(e - exponent()), exactly.
    const int shift = 2 * (scaled.exponent() - e);
    EXPECT_EQ(TimesPowerOfTwo(scaled.eigenvalues(), shift), plain.eigenvalues()) << e;
    EXPECT_EQ(std::ldexp(scaled.trace(), shift), plain.trace()) << e;
    EXPECT_EQ(std::ldexp(scaled.dropped(), shift), plain.dropped()) << e;
    EXPECT_GT(plain.dropped(), 0.0);
  }
}

// A run on its way to diverging: the estimates grow by 2^20 a push over 50 pushes, here from norm ~1, ~2^-500
// and ~2^-1000, so that each run crosses the range boundaries at different pushes. The three give the same
// eigenvectors bit for bit, stay healthy and orthonormal, and the newest estimate (2^40 times the variance of
// the one before) is the top eigenvector. With the range at 2^+-300 instead of 2^+-100 the three differed
// from push 10 on, and orthogonality fell to 7e-11 at norm 2^280 (the secular solver squares reciprocals of
// eigenvalue differences, which overflowed or underflowed).
TEST(DecayedCovariance, EstimatesGrowingThroughEveryScaleKeepTheEigenpairs) {
  const int n = 20;
  std::vector<DecayedCovariance> c(3, DecayedCovariance(n, 0.9, 1e-3, 3));
  const int offsets[] = {0, -500, -1000};
  for (int t = 0; t <= 50; ++t) {
    for (int i = 0; i < 3; ++i) {
      c[static_cast<size_t>(i)].Push(TimesPowerOfTwo(Estimate(n, t), 20 * t + offsets[i]));
      ASSERT_TRUE(c[static_cast<size_t>(i)].healthy()) << t;
    }
    const DecayedCovariance& x = c[0];
    ASSERT_GE(x.rank(), std::min(t + 1, 3)) << t;
    ASSERT_TRUE(x.eigenvalues().allFinite()) << t;
    const Eigen::MatrixXd u = x.TopEigenvectors(x.rank());
    ASSERT_EQ(c[1].TopEigenvectors(c[1].rank()), u) << t;
    ASSERT_EQ(c[2].TopEigenvectors(c[2].rank()), u) << t;
    ASSERT_LT((u.transpose() * u - Eigen::MatrixXd::Identity(x.rank(), x.rank())).norm(), 1e-13) << t;
    ASSERT_GT(std::abs(u.col(0).dot(Estimate(n, t).normalized())), 1.0 - 1e-9) << t;
  }
  EXPECT_GT(c[0].exponent(), 990);
  EXPECT_GT(c[1].exponent(), 490);
  EXPECT_EQ(c[2].exponent(), 0);
}

// The scale follows the state: extreme estimates set it, and once decay has brought the trace back into
// range (the new estimates being ordinary) it returns to 0. A state saved at an extreme scale carries its
// exponent and continues bit-identically; an ordinary one has none, as before the scaling existed.
TEST(DecayedCovariance, ScaleFollowsTheStateAndRoundTrips) {
  const int n = 10;
  DecayedCovariance a(n, 0.5, 1e-3), b(n, 0.5, 1e-3);
  for (int t = 0; t < 4; ++t) a.Push(TimesPowerOfTwo(Estimate(n, t), 900));
  EXPECT_GT(a.exponent(), 900);
  ASSERT_EQ(a.rank(), 4);
  nlohmann::json saved = testing::ExpectExponentRoundTrips(a, b);
  EXPECT_EQ(b.TopEigenvectors(4), a.TopEigenvectors(4));
  int pushes = 0;
  for (DecayedCovariance* x : {&a, &b}) {
    for (int t = 4; t < 4000 && x->exponent() != 0; ++t) x->Push(Estimate(n, t));
    pushes = static_cast<int>(x->pushes());
  }
  EXPECT_EQ(a.exponent(), 0);
  EXPECT_EQ(b.pushes(), a.pushes());
  EXPECT_GT(pushes, 1000);  // 0.5^t takes the 2^(2 x 900) trace below 2^600
  EXPECT_EQ(b.eigenvalues(), a.eigenvalues());
  EXPECT_EQ(b.ToDense(), a.ToDense());
  EXPECT_TRUE(a.eigenvalues().allFinite());
  a.SaveState(&saved);
  EXPECT_FALSE(saved.contains("exponent"));
}

// A saved exponent is an integer within the binary exponents of doubles; anything else is refused naming
// it, the covariance (here itself at an extreme scale) left as it was.
TEST(DecayedCovariance, LoadStateRefusesAnExponentNoRunProduces) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 10;
  DecayedCovariance a(n, 0.9, 1e-3), b(n, 0.9, 1e-3);
  for (int t = 0; t < 5; ++t) a.Push(TimesPowerOfTwo(Estimate(n, t), 700));
  b.Push(TimesPowerOfTwo(Estimate(n, 9), -700));
  ASSERT_LT(b.exponent(), -600);
  nlohmann::json saved;
  a.SaveState(&saved);
  const std::string range = " must be an integer in [-1074, 1024]";
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", 2.5), "DecayedCovariance: saved exponent = 2.5" + range);
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", 5000), "saved exponent = 5000" + range);
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", -1075), "saved exponent = -1075" + range);
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", "7"), "saved exponent = \"7\"" + range);
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", nullptr), "saved exponent = null" + range);
  b.LoadState(saved);
  EXPECT_EQ(b.exponent(), a.exponent());
  b.LoadState(Edited(saved, "/exponent", 0));  // loads: 0 is what a state without the field means
  EXPECT_EQ(b.exponent(), 0);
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
