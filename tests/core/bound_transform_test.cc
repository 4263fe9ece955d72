#include "sges/core/bound_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace sges {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The boxes of the tests: wide and narrow, around zero and far from it (a_l and a_u then differ).
struct Interval {
  double lower, upper;
};
const Interval kBoxes[] = {{-1, 1}, {0, 10}, {-5, 5}, {2, 2.001}, {-1000, -990}, {1e6, 1e6 + 3}};

// The widths of the quadratic pieces, as the header gives them.
double Al(const Interval& b) { return std::min((b.upper - b.lower) / 2, (1 + std::abs(b.lower)) / 20); }
double Au(const Interval& b) { return std::min((b.upper - b.lower) / 2, (1 + std::abs(b.upper)) / 20); }

TEST(BoundTransform, IsTheClosedFormOnTheUnitBox) {
  // [-1, 1]: a_l = a_u = min(1, 2 / 20) = 0.1; the pieces are -1 + (x + 1.1)^2 / 0.4 and 1 - (x - 1.1)^2 /
  // 0.4.
  EXPECT_EQ(TransformIntoBounds(0.5, -1, 1), 0.5);
  EXPECT_EQ(TransformIntoBounds(-0.9, -1, 1), -0.9);
  EXPECT_EQ(TransformIntoBounds(0.9, -1, 1), 0.9);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(-1.0, -1, 1), -1 + 0.1 * 0.1 / 0.4);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(-1.1, -1, 1), -1.0);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(1.05, -1, 1), 1 - 0.05 * 0.05 / 0.4);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(1.1, -1, 1), 1.0);
  // Outside [-1.1, 1.1], mirrored with period 2 (2 + 0.1 + 0.1) = 4.4.
  EXPECT_DOUBLE_EQ(TransformIntoBounds(1.3, -1, 1), TransformIntoBounds(0.9, -1, 1));
  EXPECT_DOUBLE_EQ(TransformIntoBounds(-1.5, -1, 1), TransformIntoBounds(-0.7, -1, 1));
  EXPECT_NEAR(TransformIntoBounds(0.5 + 4.4, -1, 1), 0.5, 1e-14);  // a few ulps of 4.4 from the shift
  EXPECT_NEAR(TransformIntoBounds(0.5 - 3 * 4.4, -1, 1), 0.5, 1e-14);
}

TEST(BoundTransform, IsTheIdentityExactlyBetweenTheQuadraticPieces) {
  std::mt19937_64 rng(1);
  for (const Interval& b : kBoxes) {
    std::uniform_real_distribution<double> inside(b.lower + Al(b), b.upper - Au(b));
    for (int i = 0; i < 1000; ++i) {
      const double x = inside(rng);
      EXPECT_EQ(TransformIntoBounds(x, b.lower, b.upper), x);
      EXPECT_EQ(GenotypeInBounds(x, b.lower, b.upper), x);
    }
  }
}

TEST(BoundTransform, EveryGenotypeMapsIntoTheBox) {
  std::mt19937_64 rng(2);
  for (const Interval& b : kBoxes) {
    for (double scale : {1e-3, 1.0, 1e3, 1e9, 1e300}) {
      std::normal_distribution<double> z(0.0, scale);
      for (int i = 0; i < 2000; ++i) {
        const double x = (b.lower + b.upper) / 2 + z(rng);
        const double y = TransformIntoBounds(x, b.lower, b.upper);
        ASSERT_GE(y, b.lower) << x;
        ASSERT_LE(y, b.upper) << x;
      }
    }
    EXPECT_EQ(TransformIntoBounds(kInf, b.lower, b.upper), b.upper);
    EXPECT_EQ(TransformIntoBounds(-kInf, b.lower, b.upper), b.lower);
    EXPECT_TRUE(std::isnan(TransformIntoBounds(std::nan(""), b.lower, b.upper)));
  }
}

TEST(BoundTransform, IsContinuousAtTheJoinsAndMirroredAtTheEndsOfItsPeriod) {
  for (const Interval& b : kBoxes) {
    const double al = Al(b), au = Au(b), w = b.upper - b.lower;
    // Value and slope at the joins with the linear part: across [join - h, join + h] the map rises by
    // 2h - h^2 / (4a), so (rise / 2h) is 1 within h / (8a) = 1.25e-7 for h = 1e-6 a, plus the rounding of
    // join +/- h (a few ulps of join, at most 2e-4 of 2h here); a jump or a kink would be far off.
    for (auto [join, a] : {std::pair{b.lower + al, al}, std::pair{b.upper - au, au}}) {
      const double h = 1e-6 * a;
      const double left = TransformIntoBounds(join - h, b.lower, b.upper);
      const double right = TransformIntoBounds(join + h, b.lower, b.upper);
      EXPECT_NEAR((right - left) / (2 * h), 1.0, 1e-3) << join;
    }
    // The bounds are reached at lower - a_l and upper + a_u, where the map turns back (mirror).
    EXPECT_DOUBLE_EQ(TransformIntoBounds(b.lower - al, b.lower, b.upper), b.lower);
    EXPECT_DOUBLE_EQ(TransformIntoBounds(b.upper + au, b.lower, b.upper), b.upper);
    for (double d : {0.1, 0.5, 0.9}) {
      EXPECT_NEAR(TransformIntoBounds(b.lower - al - d * w, b.lower, b.upper),
                  TransformIntoBounds(b.lower - al + d * w, b.lower, b.upper),
                  1e-9 * (1 + std::abs(b.lower)));
      EXPECT_NEAR(TransformIntoBounds(b.upper + au + d * w, b.lower, b.upper),
                  TransformIntoBounds(b.upper + au - d * w, b.lower, b.upper),
                  1e-9 * (1 + std::abs(b.upper)));
    }
    const double period = 2 * (w + al + au);
    for (double x : {b.lower + 0.3 * w, b.lower - 0.5 * al, b.upper + 0.2 * au}) {
      EXPECT_NEAR(TransformIntoBounds(x + 7 * period, b.lower, b.upper),
                  TransformIntoBounds(x, b.lower, b.upper),
                  1e-9 * (1 + std::abs(b.lower) + std::abs(b.upper)));
    }
  }
}

TEST(BoundTransform, GenotypeInBoundsIsARightInverse) {
  std::mt19937_64 rng(3);
  for (const Interval& b : kBoxes) {
    std::uniform_real_distribution<double> in(b.lower, b.upper);
    for (int i = 0; i < 1000; ++i) {
      const double y = i == 0 ? b.lower : i == 1 ? b.upper : in(rng);
      const double x = GenotypeInBounds(y, b.lower, b.upper);
      EXPECT_GE(x, b.lower - Al(b));
      EXPECT_LE(x, b.upper + Au(b));
      EXPECT_NEAR(TransformIntoBounds(x, b.lower, b.upper), y, 1e-12 * (1 + std::abs(y)));
    }
    // Outside the box: the genotype of the projection.
    EXPECT_EQ(GenotypeInBounds(b.upper + 5, b.lower, b.upper), GenotypeInBounds(b.upper, b.lower, b.upper));
    EXPECT_EQ(GenotypeInBounds(b.lower - 5, b.lower, b.upper), GenotypeInBounds(b.lower, b.lower, b.upper));
  }
}

TEST(BoundTransform, OneSidedBoxesMirrorWithoutAPeriodAndNoBoundsIsTheIdentity) {
  // lower = 0 only: a_l = 1 / 20; x >= 0.05 is itself, x < -0.05 is mirrored at -0.05.
  EXPECT_EQ(TransformIntoBounds(1e6, 0, kInf), 1e6);
  EXPECT_EQ(TransformIntoBounds(0.05, 0, kInf), 0.05);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(-0.05, 0, kInf), 0.0);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(-1.0, 0, kInf), TransformIntoBounds(0.9, 0, kInf));
  EXPECT_EQ(TransformIntoBounds(-1e6, 0, kInf), 1e6 - 0.1);
  EXPECT_EQ(TransformIntoBounds(-kInf, 0, kInf), 0.0);
  EXPECT_EQ(TransformIntoBounds(kInf, 0, kInf), kInf);
  // upper = 3 only: a_u = 4 / 20 = 0.2.
  EXPECT_EQ(TransformIntoBounds(-1e6, -kInf, 3), -1e6);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(3.2, -kInf, 3), 3.0);
  EXPECT_DOUBLE_EQ(TransformIntoBounds(4.0, -kInf, 3), TransformIntoBounds(2.4, -kInf, 3));
  EXPECT_LE(TransformIntoBounds(1e300, -kInf, 3), 3.0);
  EXPECT_NEAR(TransformIntoBounds(GenotypeInBounds(2.95, -kInf, 3), -kInf, 3), 2.95, 1e-15);
  for (double x : {-1e300, -2.0, 0.0, 7.5, 1e300}) {
    EXPECT_EQ(TransformIntoBounds(x, -kInf, kInf), x);
    EXPECT_EQ(GenotypeInBounds(x, -kInf, kInf), x);
  }
}

}  // namespace
}  // namespace sges
