#include "sges/es/tall_product.h"

#include <span>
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

// out(r : r + kRows, c) = s * e[c][r : r + kRows] + g(r : r + kRows, :) w(:, c) for c < cols, the
// scaled e rounded before the sum (as a copy followed by an accumulating product would round it).
template <int cols>
void BlockAdd(const double* g, Eigen::Index gs, int k, const double* w, Eigen::Index ws,
              const double* const* e, double s, Eigen::Index r, double* out, Eigen::Index os) {
  using Eigen::internal::padd;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pstoreu;
  Column acc[cols];
  Products<cols>(g, gs, k, w, ws, acc);
  const Packet scale = Eigen::internal::pset1<Packet>(s);
  for (int c = 0; c < cols; ++c) {
    for (int h = 0; h < kRows; h += kPacket) {
      Packet scaled = pmul(scale, ploadu<Packet>(e[c] + r + h));
      KeepRounded(scaled);
      pstoreu(out + c * os + h, padd(scaled, ploadu<Packet>(acc[c].data() + h)));
    }
  }
}

}  // namespace

void MultiplyTallAdd(const Eigen::Ref<const Eigen::MatrixXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& w,
                     std::span<const double* const> e, double e_scale, Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index n = g.rows(), m = w.cols();
  const int k = static_cast<int>(g.cols());
  CheckSizes("MultiplyTallAdd", n, k, w.rows(), m, out.rows(), out.cols());
  if (static_cast<Eigen::Index>(e.size()) != m) {
    throw std::invalid_argument("MultiplyTallAdd: " + std::to_string(e.size()) + " vectors e for " +
                                std::to_string(m) + " columns");
  }
  const Eigen::Index gs = g.outerStride(), ws = w.outerStride(), os = out.outerStride();
  const Eigen::Index full_rows = n / kRows * kRows;
  const Eigen::Index blocks = m / kCols;
  // The e vectors come from memory, not the cache: each row step prefetches the e entries kAhead rows
  // further on in processing order (down the block's columns, then into the next block's), so that their
  // loads overlap the arithmetic. Of 32 to 2048 rows ahead, 64 to 512 were fastest, within the noise of
  // one another (bench/core_bench.cc, BM_TallProductAdd).
  constexpr Eigen::Index kAhead = 128;
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index j = b * kCols;
    for (Eigen::Index r = 0; r < full_rows; r += kRows) {
      Eigen::Index pr = r + kAhead, pb = b;
      if (pr >= full_rows) {
        pr -= full_rows;
        ++pb;
      }
      if (pb < blocks && pr < full_rows) {
        for (int c = 0; c < kCols; ++c) {
          const double* p = e[pb * kCols + c] + pr;
          __builtin_prefetch(p);
          __builtin_prefetch(p + kRows / 2);
        }
      }
      BlockAdd<kCols>(g.data() + r, gs, k, w.data() + j * ws, ws, e.data() + j, e_scale, r,
                      out.data() + j * os + r, os);
    }
  }
  for (Eigen::Index j = blocks * kCols; j < m; ++j) {
    for (Eigen::Index r = 0; r < full_rows; r += kRows) {
      BlockAdd<1>(g.data() + r, gs, k, w.data() + j * ws, ws, e.data() + j, e_scale, r,
                  out.data() + j * os + r, os);
    }
  }
  if (full_rows < n) {
    const Eigen::Index rest = n - full_rows;
    for (Eigen::Index j = 0; j < m; ++j) {
      out.col(j).tail(rest) = e_scale * Eigen::Map<const Eigen::VectorXd>(e[j] + full_rows, rest);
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
