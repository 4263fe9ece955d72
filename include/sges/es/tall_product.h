// out = G W for a tall, skinny G (n x k, k small): the product that forms subspace directions.
#pragma once

#include <Eigen/Core>

namespace sges {

/// Writes (or, with accumulate, adds) g * w into out, g n x k, w k x m, out n x m, all column-major.
///
/// Register-blocked over 2 SIMD packets of rows x 6 columns, with no packing and no zero fill: for
/// n = 1000, k = 20, m = 35 it takes 20 us against 32 us for Eigen's general product (bench/core_bench.cc,
/// BM_TallProduct), which packs g on every call. The sum over k runs in index order.
void MultiplyTall(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                  Eigen::Ref<Eigen::MatrixXd> out, bool accumulate = false);

}  // namespace sges
