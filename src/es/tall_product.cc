#include "sges/es/tall_product.h"

#include <stdexcept>
#include <string>

namespace sges {
namespace {

constexpr int kPacket = Eigen::internal::packet_traits<double>::size;
constexpr int kRows = 2 * kPacket;
constexpr int kCols = 6;
using Column = Eigen::Matrix<double, kRows, 1>;

// out(r : r + kRows, 0 : cols) (+)= g(r : r + kRows, :) w(:, 0 : cols); strides are the outer strides.
template <int cols>
void Block(const double* g, Eigen::Index gs, int k, const double* w, Eigen::Index ws, double* out,
           Eigen::Index os, bool accumulate) {
  Column acc[cols];
  for (int c = 0; c < cols; ++c) acc[c].setZero();
  for (int l = 0; l < k; ++l) {
    const Column x = Eigen::Map<const Column>(g + l * gs);
    for (int c = 0; c < cols; ++c) acc[c] += x * w[l + c * ws];
  }
  for (int c = 0; c < cols; ++c) {
    Eigen::Map<Column> o(out + c * os);
    if (accumulate) {
      o += acc[c];
    } else {
      o = acc[c];
    }
  }
}

}  // namespace

void MultiplyTall(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                  Eigen::Ref<Eigen::MatrixXd> out, bool accumulate) {
  const Eigen::Index n = g.rows(), m = w.cols();
  const int k = static_cast<int>(g.cols());
  if (w.rows() != k || out.rows() != n || out.cols() != m) {
    throw std::invalid_argument("MultiplyTall: sizes " + std::to_string(n) + "x" + std::to_string(k) + " * " +
                                std::to_string(w.rows()) + "x" + std::to_string(m) + " -> " +
                                std::to_string(out.rows()) + "x" + std::to_string(out.cols()));
  }
  const Eigen::Index gs = g.outerStride(), ws = w.outerStride(), os = out.outerStride();
  Eigen::Index r = 0;
  for (; r + kRows <= n; r += kRows) {
    Eigen::Index j = 0;
    for (; j + kCols <= m; j += kCols) {
      Block<kCols>(g.data() + r, gs, k, w.data() + j * ws, ws, out.data() + j * os + r, os, accumulate);
    }
    for (; j < m; ++j)
      Block<1>(g.data() + r, gs, k, w.data() + j * ws, ws, out.data() + j * os + r, os, accumulate);
  }
  if (r < n) {
    const Eigen::Index rest = n - r;
    if (accumulate) {
      out.bottomRows(rest).noalias() += g.bottomRows(rest) * w;
    } else {
      out.bottomRows(rest).noalias() = g.bottomRows(rest) * w;
    }
  }
}

}  // namespace sges
