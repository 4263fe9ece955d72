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

/// Rows per panel of the panel-major layout of MultiplyTallAdd's e.
///
/// Fixed, not the SIMD width, so that which noise-table entries a Guided ES direction gets is the same on
/// every machine.
inline constexpr int kNoisePanelRows = 16;

/// Returns where entry (row, col) of an n x m matrix stored panel-major lies.
///
/// Panel-major: the rows are cut into panels of kNoisePanelRows (the last one holds the n % kNoisePanelRows
/// rows left, if any), the panels lie one after another, each column-major.
Eigen::Index PanelOffset(Eigen::Index row, Eigen::Index col, Eigen::Index n, Eigen::Index m);

/// Writes out = e_scale * E + g * w, E the n x m matrix stored panel-major at e (see PanelOffset).
///
/// Bit for bit what copying e_scale * E into out and calling MultiplyTall with accumulate gives, in one
/// pass over out and over E in memory order, prefetching E (a block of a noise table much larger than
/// the cache) a panel ahead of its use, so that reading it overlaps the arithmetic.
void MultiplyTallAdd(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                     const double* e, double e_scale, Eigen::Ref<Eigen::MatrixXd> out);

}  // namespace sges
