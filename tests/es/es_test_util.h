// Helpers shared by the tests of the ES strategies and their direction samplers.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>

#include "sges/core/noise_table.h"
#include "sges/es/direction_sampler.h"
#include "throws.h"

namespace sges::testing {

/// Returns the count directions s draws for iteration stream from table (run seed 3).
inline DirectionSet DrawSet(DirectionSampler& s, const NoiseTable& table, std::uint64_t stream, int count,
                            Normalization norm = Normalization::kGaussian) {
  DirectionSet set;
  SampleRequest req;
  req.seed = 3;
  req.stream = stream;
  req.count = count;
  req.table = &table;
  req.normalization = norm;
  s.Sample(req, &set);
  return set;
}

using sges_test::ExpectRefused;
using sges_test::InvalidArgumentMessage;

/// Expects every entry of the empirical second moment of the columns of eps to lie within 5 standard errors
/// (estimated from the draws as sd(eps_i eps_j) / sqrt(m)) of sigma's; a names the case in messages.
inline void ExpectSecondMomentNear(const Eigen::MatrixXd& eps, const Eigen::MatrixXd& sigma, double a) {
  const double m = static_cast<double>(eps.cols());
  for (int i = 0; i < eps.rows(); ++i) {
    for (int j = 0; j < eps.rows(); ++j) {
      const Eigen::ArrayXd prod = eps.row(i).array() * eps.row(j).array();
      const double mean = prod.mean();
      const double se = std::sqrt((prod - mean).square().sum() / (m - 1) / m);
      EXPECT_NEAR(mean, sigma(i, j), 5 * se) << "a = " << a << ", entry (" << i << ", " << j << ")";
    }
  }
}

}  // namespace sges::testing
