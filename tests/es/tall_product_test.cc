#include "sges/es/tall_product.h"

#include <gtest/gtest.h>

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

TEST(MultiplyTall, RejectsMismatchedSizes) {
  Eigen::MatrixXd out(5, 3);
  EXPECT_THROW(MultiplyTall(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(3, 3), out),
               std::invalid_argument);
  EXPECT_THROW(MultiplyTall(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(2, 3), out),
               std::invalid_argument);
}

}  // namespace
}  // namespace sges
