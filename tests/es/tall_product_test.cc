#include "sges/es/tall_product.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace sges {
namespace {

// Every row and column remainder of the blocking, against Eigen's product.
TEST(MultiplyTall, MatchesEigenForEveryRemainder) {
  for (int n : {1, 7, 16, 17, 33, 1000}) {
    for (int k : {1, 3, 20}) {
      for (int m : {1, 5, 6, 7, 13}) {
        const Eigen::MatrixXd g = Eigen::MatrixXd::Random(n, k), w = Eigen::MatrixXd::Random(k, m);
        const Eigen::MatrixXd start = Eigen::MatrixXd::Random(n, m);
        Eigen::MatrixXd out = start;
        MultiplyTall(g, w, out);
        EXPECT_LT((out - g * w).cwiseAbs().maxCoeff(), 1e-13 * k) << n << " " << k << " " << m;
        out = start;
        MultiplyTall(g, w, out, /*accumulate=*/true);
        EXPECT_LT((out - start - g * w).cwiseAbs().maxCoeff(), 1e-13 * k) << n << " " << k << " " << m;
      }
    }
  }
}

TEST(MultiplyTall, WorksOnBlocksOfLargerMatrices) {
  const Eigen::MatrixXd big_g = Eigen::MatrixXd::Random(50, 10), w = Eigen::MatrixXd::Random(4, 9);
  Eigen::MatrixXd big_out = Eigen::MatrixXd::Zero(50, 12);
  MultiplyTall(big_g.leftCols(4), w, big_out.middleCols(2, 9));
  EXPECT_LT((big_out.middleCols(2, 9) - big_g.leftCols(4) * w).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(big_out.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(big_out.col(11).cwiseAbs().maxCoeff(), 0.0);
}

// Every entry of an n x m matrix has its own place in the panel-major layout, and the places fill
// [0, n m): panels one after another, each column-major.
TEST(PanelOffset, IsABijectionOntoTheBlock) {
  for (int n : {1, 15, 16, 17, 40, 1000}) {
    for (int m : {1, 3, 50}) {
      std::vector<int> hits(static_cast<size_t>(n) * m, 0);
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Index q = PanelOffset(i, j, n, m);
          ASSERT_GE(q, 0);
          ASSERT_LT(q, static_cast<Eigen::Index>(n) * m);
          ++hits[static_cast<size_t>(q)];
        }
      }
      EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << n << " " << m;
    }
  }
  // n = 40, m = 3: panels of 16, 16 and 8 rows.
  EXPECT_EQ(PanelOffset(0, 1, 40, 3), 16);
  EXPECT_EQ(PanelOffset(17, 0, 40, 3), 49);
  EXPECT_EQ(PanelOffset(33, 2, 40, 3), 96 + 16 + 1);
}

// The fused form must give exactly the bits of the two steps it replaces (Guided ES's directions, and so
// its trajectories, do not depend on which one runs).
TEST(MultiplyTallAdd, EqualsCopyThenAccumulateBitForBit) {
  for (int n : {1, 7, 16, 17, 40, 300, 1000}) {
    for (int k : {1, 3, 20}) {
      for (int m : {1, 2, 5, 6, 7, 13, 50}) {
        const Eigen::MatrixXd g = Eigen::MatrixXd::Random(n, k), w = Eigen::MatrixXd::Random(k, m);
        const Eigen::VectorXd source = Eigen::VectorXd::Random(static_cast<Eigen::Index>(n) * m + 1);
        const double* e = source.data() + 1;  // an unaligned start too
        Eigen::MatrixXd expected(n, m);
        for (int j = 0; j < m; ++j) {
          for (int i = 0; i < n; ++i) expected(i, j) = 0.7 * e[PanelOffset(i, j, n, m)];
        }
        MultiplyTall(g, w, expected, /*accumulate=*/true);
        Eigen::MatrixXd out = Eigen::MatrixXd::Constant(n, m, 99.0);
        MultiplyTallAdd(g, w, e, 0.7, out);
        EXPECT_TRUE((out.array() == expected.array()).all()) << n << " " << k << " " << m;
      }
    }
  }
}

TEST(MultiplyTallAdd, RejectsMismatchedSizes) {
  Eigen::MatrixXd out(5, 3);
  const double x[15] = {};
  EXPECT_THROW(MultiplyTallAdd(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(3, 3), x, 1.0, out),
               std::invalid_argument);
  EXPECT_THROW(MultiplyTallAdd(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(2, 3), x, 1.0, out),
               std::invalid_argument);
}

TEST(MultiplyTall, RejectsMismatchedSizes) {
  Eigen::MatrixXd out(5, 3);
  EXPECT_THROW(MultiplyTall(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(3, 3), out),
               std::invalid_argument);
  EXPECT_THROW(MultiplyTall(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(2, 3), out),
               std::invalid_argument);
}

}  // namespace
}  // namespace sges
