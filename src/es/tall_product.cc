#include "sges/es/tall_product.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sges {
namespace {

constexpr int kPacket = Eigen::internal::packet_traits<double>::size;
constexpr int kRows = 2 * kPacket;
constexpr int kCols = 6;
using Column = Eigen::Matrix<double, kRows, 1>;
using Packet = Eigen::internal::packet_traits<double>::type;

// Makes p opaque to the optimiser, so that a product rounded into p is not contracted with a following sum
// into one fused multiply-add. With SSE p stays in its register: a memory operand, as before, made the pass
// of MultiplyTallAdd about 12% slower (39.6-47.3 against 34.8-41.3 us, the two called in turn in one
// process).
inline void KeepRounded(Packet& p) {
#if defined(__SSE2__)
  asm("" : "+x"(p));
#else
  asm("" : "+m"(p));
#endif
}

// acc[c] = g(r : r + kRows, :) w(:, c) for c < cols, g already offset to row r; the sum runs in l order.
template <int cols>
inline void Products(const double* g, Eigen::Index gs, int k, const double* w, Eigen::Index ws, Column* acc) {
  for (int c = 0; c < cols; ++c) acc[c].setZero();
  for (int l = 0; l < k; ++l) {
    const Column x = Eigen::Map<const Column>(g + l * gs);
    for (int c = 0; c < cols; ++c) acc[c] += x * w[l + c * ws];
  }
}

// out(r : r + kRows, 0 : cols) (+)= g(r : r + kRows, :) w(:, 0 : cols); strides are the outer strides.
template <int cols>
void Block(const double* g, Eigen::Index gs, int k, const double* w, Eigen::Index ws, double* out,
           Eigen::Index os, bool accumulate) {
  Column acc[cols];
  Products<cols>(g, gs, k, w, ws, acc);
  for (int c = 0; c < cols; ++c) {
    Eigen::Map<Column> o(out + c * os);
    if (accumulate) {
      o += acc[c];
    } else {
      o = acc[c];
    }
  }
}

void CheckSizes(const char* who, Eigen::Index n, Eigen::Index k, Eigen::Index w_rows, Eigen::Index m,
                Eigen::Index out_rows, Eigen::Index out_cols) {
  if (w_rows != k || out_rows != n || out_cols != m) {
    throw std::invalid_argument(std::string(who) + ": sizes " + std::to_string(n) + "x" + std::to_string(k) +
                                " * " + std::to_string(w_rows) + "x" + std::to_string(m) + " -> " +
                                std::to_string(out_rows) + "x" + std::to_string(out_cols));
  }
}

// out(r : r + kRows, c) = s * e[c * es : c * es + kRows] + g(r : r + kRows, :) w(:, c) for c < cols, g
// already offset to row r and e to this block's rows of column 0; the scaled e is rounded before the sum
// (as a copy followed by an accumulating product would round it).
template <int cols>
void BlockAdd(const double* g, Eigen::Index gs, int k, const double* w, Eigen::Index ws, const double* e,
              Eigen::Index es, double s, double* out, Eigen::Index os) {
  using Eigen::internal::padd;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pstoreu;
  Column acc[cols];
  Products<cols>(g, gs, k, w, ws, acc);
  const Packet scale = Eigen::internal::pset1<Packet>(s);
  for (int c = 0; c < cols; ++c) {
    for (int h = 0; h < kRows; h += kPacket) {
      Packet scaled = pmul(scale, ploadu<Packet>(e + c * es + h));
      KeepRounded(scaled);
      pstoreu(out + c * os + h, padd(scaled, ploadu<Packet>(acc[c].data() + h)));
    }
  }
}

}  // namespace

Eigen::Index PanelOffset(Eigen::Index row, Eigen::Index col, Eigen::Index n, Eigen::Index m) {
  const Eigen::Index first = row / kNoisePanelRows * kNoisePanelRows;
  const Eigen::Index height = std::min<Eigen::Index>(kNoisePanelRows, n - first);
  return first * m + col * height + (row - first);
}

void MultiplyTallAdd(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                     const double* e, double e_scale, Eigen::Ref<Eigen::MatrixXd> out) {
  static_assert(kNoisePanelRows % kRows == 0, "a block of rows must lie in one panel");
  const Eigen::Index n = g.rows(), m = w.cols();
  const int k = static_cast<int>(g.cols());
  CheckSizes("MultiplyTallAdd", n, k, w.rows(), m, out.rows(), out.cols());
  const Eigen::Index gs = g.outerStride(), ws = w.outerStride(), os = out.outerStride();
  const Eigen::Index full_rows = n / kRows * kRows;
  const Eigen::Index panel = kNoisePanelRows * m;  // entries of a full panel
  for (Eigen::Index r = 0; r < full_rows; r += kRows) {
    const Eigen::Index first = r / kNoisePanelRows * kNoisePanelRows;
    const Eigen::Index height = std::min<Eigen::Index>(kNoisePanelRows, n - first);
    const double* ep = e + first * m + (r - first);  // column 0 of this block's rows
    // The panels follow one another in memory, so the next one is fetched while this one is used: each
    // column block prefetches its own part of it (one prefetch per 64-byte line), one panel ahead
    // (docs/performance.md: two or four panels ahead, the whole next panel at once, or none were slower).
    const bool ahead = r == first && first + 2 * kNoisePanelRows <= n;
    Eigen::Index j = 0;
    for (; j + kCols <= m; j += kCols) {
      if (ahead) {
        const double* next = e + first * m + panel + j * kNoisePanelRows;
        for (int q = 0; q < kCols * kNoisePanelRows; q += 8) __builtin_prefetch(next + q);
      }
      BlockAdd<kCols>(g.data() + r, gs, k, w.data() + j * ws, ws, ep + j * height, height, e_scale,
                      out.data() + j * os + r, os);
    }
    for (; j + 2 <= m; j += 2) {
      BlockAdd<2>(g.data() + r, gs, k, w.data() + j * ws, ws, ep + j * height, height, e_scale,
                  out.data() + j * os + r, os);
    }
    for (; j < m; ++j) {
      BlockAdd<1>(g.data() + r, gs, k, w.data() + j * ws, ws, ep + j * height, height, e_scale,
                  out.data() + j * os + r, os);
    }
  }
  if (full_rows < n) {
    const Eigen::Index rest = n - full_rows;
    // These rows lie in the last panel (it starts at or before full_rows), where each column is contiguous.
    for (Eigen::Index j = 0; j < m; ++j) {
      out.col(j).tail(rest) =
          e_scale * Eigen::Map<const Eigen::VectorXd>(e + PanelOffset(full_rows, j, n, m), rest);
    }
    out.bottomRows(rest).noalias() += g.bottomRows(rest) * w;
  }
}

void MultiplyTall(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                  Eigen::Ref<Eigen::MatrixXd> out, bool accumulate) {
  const Eigen::Index n = g.rows(), m = w.cols();
  const int k = static_cast<int>(g.cols());
  CheckSizes("MultiplyTall", n, k, w.rows(), m, out.rows(), out.cols());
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
