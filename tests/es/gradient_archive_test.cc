#include "sges/es/gradient_archive.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "edited_state.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

// The largest |U^T U - I| entry.
double OrthonormalityError(const Eigen::MatrixXd& u) {
  return (u.transpose() * u - Eigen::MatrixXd::Identity(u.cols(), u.cols())).cwiseAbs().maxCoeff();
}

TEST(GradientArchive, BasisIsOrthonormalAndSpansTheArchive) {
  const int n = 200, k = 8;
  GradientArchive archive(n, k);
  for (int i = 0; i < 13; ++i) archive.Push(InitialPoint(100 + i, n));  // wraps around the ring
  ASSERT_TRUE(archive.full());
  ASSERT_EQ(archive.rank(), k);
  const Eigen::MatrixXd u = archive.Basis();
  EXPECT_LT(OrthonormalityError(u), 1e-12);
  // Every stored estimate is reproduced by its projection on span(U).
  const Eigen::MatrixXd g = archive.columns();
  const Eigen::MatrixXd residual = g - u * (u.transpose() * g);
  EXPECT_LT(residual.norm(), 1e-10 * g.norm());
  // And span(U) is exactly span(G): the projector equals that of a Householder QR of G.
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, k);
  EXPECT_LT((u * u.transpose() - q * q.transpose()).norm(), 1e-10);
}

TEST(GradientArchive, KeepsOnlyTheLastK) {
  const int n = 30, k = 3;
  GradientArchive archive(n, k);
  std::vector<Eigen::VectorXd> pushed;
  for (int i = 0; i < 7; ++i) {
    pushed.push_back(InitialPoint(i, n));
    archive.Push(pushed.back());
  }
  const Eigen::MatrixXd u = archive.Basis();
  for (int i = 4; i < 7; ++i) EXPECT_LT((pushed[i] - u * (u.transpose() * pushed[i])).norm(), 1e-10);
  // An evicted estimate is (almost surely) not in the span.
  EXPECT_GT((pushed[3] - u * (u.transpose() * pushed[3])).norm(), 0.1);
}

TEST(GradientArchive, RankRevealsDependentEstimates) {
  const int n = 50;
  GradientArchive archive(n, 4);
  const Eigen::VectorXd a = InitialPoint(1, n), b = InitialPoint(2, n);
  archive.Push(a);
  archive.Push(b);
  archive.Push(2.0 * a - b);
  archive.Push(Eigen::VectorXd::Zero(n));
  EXPECT_EQ(archive.rank(), 2);
  EXPECT_LT(OrthonormalityError(archive.Basis()), 1e-10);
  GradientArchive zeros(n, 2);
  zeros.Push(Eigen::VectorXd::Zero(n));
  EXPECT_EQ(zeros.rank(), 0);
}

TEST(GradientArchive, ProjectCoordinatesMatchesTheBasis) {
  const int n = 40;
  GradientArchive archive(n, 5);
  for (int i = 0; i < 5; ++i) archive.Push(InitialPoint(10 + i, n));
  const Eigen::VectorXd v = InitialPoint(99, n);
  Eigen::VectorXd c(archive.rank());
  archive.ProjectCoordinates(v, c);
  EXPECT_LT((c - archive.Basis().transpose() * v).norm(), 1e-10);
}

TEST(GradientArchive, SaveLoadRoundTripsBitForBit) {
  const int n = 20;
  GradientArchive a(n, 3), b(n, 3);
  for (int i = 0; i < 4; ++i) a.Push(InitialPoint(i, n));
  nlohmann::json state;
  a.SaveState(&state);
  b.LoadState(nlohmann::json::parse(state.dump()));
  a.Push(InitialPoint(50, n));
  b.Push(InitialPoint(50, n));
  EXPECT_EQ(a.coefficients(), b.coefficients());
  EXPECT_EQ(a.columns(), b.columns());
  GradientArchive wrong(n + 1, 3);
  EXPECT_THROW(wrong.LoadState(state), std::invalid_argument);
}

// Until the ring is full, the next slot is the first free one; a state saying otherwise is refused.
TEST(GradientArchive, LoadStateRefusesARingPositionNoPushesProduce) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 20;
  GradientArchive a(n, 4), b(n, 4);
  nlohmann::json saved = testing::SavedAfterPushes(2, a, b, [n](int i) { return InitialPoint(i, n); });
  ExpectRefusedAndKept(b, Edited(saved, "/next", 3),
                       "GradientArchive: saved next = 3 must equal size = 2 until the archive is full");
  ExpectRefusedAndKept(b, Edited(saved, "/size", 5), "GradientArchive: saved archive is inconsistent");
  for (int i = 2; i < 5; ++i) a.Push(InitialPoint(i, n));  // full: the ring has wrapped to slot 1
  a.SaveState(&saved);
  EXPECT_EQ(saved.at("next"), 1);
  b.LoadState(saved);
  EXPECT_EQ(b.columns(), a.columns());
}

// Found by fuzz/state_fuzz.cc: a NaN estimate entry loaded, and every later subspace direction was NaN. Push
// takes finite estimates only, so no run saves one.
TEST(GradientArchive, NonFiniteEntriesAreRefused) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 6;
  GradientArchive a(n, 3), b(n, 3);
  const nlohmann::json saved = testing::SavedAfterPushes(3, a, b, [n](int i) { return InitialPoint(i, n); });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefusedAndKept(b, Edited(saved, "/columns/2", nan),
                       "GradientArchive: saved columns[2] = nan must be finite");
  ExpectRefusedAndKept(b, Edited(saved, "/gram/4", INFINITY),
                       "GradientArchive: saved gram[4] = inf must be finite");
  Eigen::VectorXd g = InitialPoint(5, n);
  g[3] = nan;
  const Eigen::MatrixXd before = b.columns();
  EXPECT_THROW(b.Push(g), std::invalid_argument);
  g[3] = -INFINITY;
  EXPECT_THROW(b.Push(g), std::invalid_argument);
  EXPECT_EQ(b.columns(), before);
  EXPECT_EQ(b.size(), 1);
  g.setConstant(0.75);  // finite, with its largest entry in [1/2, 1): binary exponent 0 too
  b.Push(g);
  EXPECT_EQ(b.size(), 2);
}

// Estimates of norm ~1e200 or ~1e-200 have a Gram matrix outside double's range; stored scaled by a
// power of two they give exactly the basis of the same estimates at an ordinary scale.
TEST(GradientArchive, ExtremeScalesGiveTheSameBasisBitForBit) {
  const int n = 30, k = 4;
  for (const int e : {700, -700}) {
    GradientArchive plain(n, k), scaled(n, k);
    for (int i = 0; i < 6; ++i) {
      const Eigen::VectorXd g = InitialPoint(20 + i, n);
      plain.Push(g);
      scaled.Push(g.unaryExpr([e](double x) { return std::ldexp(x, e); }));
    }
    EXPECT_EQ(plain.exponent(), 0);
    EXPECT_NE(scaled.exponent(), 0) << e;
    ASSERT_EQ(scaled.rank(), k) << e;  // unscaled, the Gram matrix is inf (e = 700) or 0 (e = -700)
    EXPECT_EQ(scaled.Basis(), plain.Basis()) << e;
    const Eigen::VectorXd v = InitialPoint(99, n);
    Eigen::VectorXd a(k), b(k);
    plain.ProjectCoordinates(v, a);
    scaled.ProjectCoordinates(v, b);
    EXPECT_EQ(a, b) << e;
  }
}

// Once the extreme estimates have left the ring, the scale returns to 1 and the columns are the estimates.
TEST(GradientArchive, ScaleFollowsTheStoredEstimatesAndRoundTrips) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 10, k = 2;
  GradientArchive a(n, k), b(n, k);
  a.Push(1e250 * InitialPoint(1, n));
  a.Push(1e250 * InitialPoint(2, n));
  EXPECT_GT(a.exponent(), 800);
  ASSERT_EQ(a.rank(), 2);
  nlohmann::json saved = testing::ExpectExponentRoundTrips(a, b);
  EXPECT_EQ(b.Basis(), a.Basis());
  for (GradientArchive* x : {&a, &b}) {
    x->Push(InitialPoint(3, n));
    EXPECT_GT(x->exponent(), 800);
    x->Push(InitialPoint(4, n));  // both 1e250 ones evicted
    EXPECT_EQ(x->exponent(), 0);
    EXPECT_EQ(x->columns().col(0), InitialPoint(3, n));
    EXPECT_EQ(x->columns().col(1), InitialPoint(4, n));
    EXPECT_EQ(x->rank(), 2);
  }
  EXPECT_EQ(b.Basis(), a.Basis());
  a.SaveState(&saved);
  EXPECT_FALSE(saved.contains("exponent"));
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", 5000),
                       "GradientArchive: saved exponent = 5000 is outside [-1074, 1024]");
  // A fraction was read as its integer part (2.5 as 2) before.
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", 2.5),
                       "GradientArchive: saved exponent = 2.5 is outside [-1074, 1024] or not an integer");
  ExpectRefusedAndKept(b, Edited(saved, "/exponent", 1e300), "GradientArchive: saved exponent = 1e+300");
}

TEST(GradientArchive, RejectsBadSizes) {
  EXPECT_THROW(GradientArchive(0, 3), std::invalid_argument);
  EXPECT_THROW(GradientArchive(3, 0), std::invalid_argument);
  GradientArchive a(3, 2);
  EXPECT_THROW(a.Push(Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace sges
