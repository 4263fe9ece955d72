#include "sges/es/tall_product.h"

#include <gtest/gtest.h>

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

// The fused form must give exactly the bits of the two steps it replaces (Guided ES's directions, and so
// its trajectories, do not depend on which one runs).
TEST(MultiplyTallAdd, EqualsCopyThenAccumulateBitForBit) {
  for (int n : {1, 7, 16, 17, 300, 1000}) {
    for (int k : {1, 3, 20}) {
      for (int m : {1, 5, 6, 7, 13, 50}) {
        const Eigen::MatrixXd g = Eigen::MatrixXd::Random(n, k), w = Eigen::MatrixXd::Random(k, m);
        const Eigen::MatrixXd source = Eigen::MatrixXd::Random(n + 3, m);
        std::vector<const double*> e;
        for (int j = 0; j < m; ++j) e.push_back(source.col(j).data() + j % 3);  // unaligned starts too
        Eigen::MatrixXd expected(n, m);
        for (int j = 0; j < m; ++j) expected.col(j) = 0.7 * Eigen::Map<const Eigen::VectorXd>(e[j], n);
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
  const double x[5] = {};
  const std::vector<const double*> two = {x, x}, three = {x, x, x};
  EXPECT_THROW(MultiplyTallAdd(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(2, 3), two, 1.0, out),
               std::invalid_argument);
  EXPECT_THROW(MultiplyTallAdd(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(3, 3), three, 1.0, out),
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
