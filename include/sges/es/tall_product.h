// out = G W for a tall, skinny G (n x k, k small): the product that forms subspace directions.
#pragma once

#include <Eigen/Core>
#include <span>

namespace sges {

/// Writes (or, with accumulate, adds) g * w into out, g n x k, w k x m, out n x m, all column-major.
///
/// Register-blocked over 2 SIMD packets of rows x 6 columns, with no packing and no zero fill: for
/// n = 1000, k = 20, m = 35 it takes 20 us against 32 us for Eigen's general product (bench/core_bench.cc,
/// BM_TallProduct), which packs g on every call. The sum over k runs in index order.
void MultiplyTall(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                  Eigen::Ref<Eigen::MatrixXd> out, bool accumulate = false);

/// Writes out.col(c) = e_scale * e[c] + g * w.col(c) for every column c, e[c] pointing at n doubles.
///
/// Bit for bit what copying e_scale * e[c] into out and calling MultiplyTall with accumulate gives, in one
/// pass over out that prefetches the e vectors (slices of a noise table much larger than the cache) ahead
/// of their use, so that reading them overlaps the arithmetic.
void MultiplyTallAdd(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                     std::span<const double* const> e, double e_scale, Eigen::Ref<Eigen::MatrixXd> out);

}  // namespace sges
