#include "sges/es/gradient_archive.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sges/core/binary_exponent.h"
#include "sges/core/finite.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges {

GradientArchive::GradientArchive(int n, int capacity)
    : g_(Eigen::MatrixXd::Zero(n, capacity)), gram_(Eigen::MatrixXd::Zero(capacity, capacity)), coef_(0, 0) {
  if (n < 1) throw std::invalid_argument("GradientArchive: n (" + std::to_string(n) + ") must be >= 1");
  if (capacity < 1) {
    throw std::invalid_argument("GradientArchive: capacity (" + std::to_string(capacity) + ") must be >= 1");
  }
  col_exp_.assign(static_cast<size_t>(capacity), kZeroVectorExponent);
}

void GradientArchive::Push(const Eigen::Ref<const Eigen::VectorXd>& g) {
  if (g.size() != g_.rows()) {
    throw std::invalid_argument("GradientArchive: estimate has size " + std::to_string(g.size()) +
                                ", expected " + std::to_string(g_.rows()));
  }
  const int exponent = LargestEntryExponent(g);
  // LargestEntryExponent is 0 for a non-finite g, and otherwise only for a largest |entry| in [1/2, 1).
  if (exponent == 0 && !g.allFinite()) {
    throw std::invalid_argument("GradientArchive: estimate has non-finite entries");
  }
  const int s = next_;
  col_exp_[static_cast<size_t>(s)] = exponent;
  if (size_ < capacity()) ++size_;
  next_ = (next_ + 1) % capacity();
  Rescale();
  if (exponent_ == 0) {
    g_.col(s) = g;
  } else {
    const int e = exponent_;
    g_.col(s) = g.unaryExpr([e](double x) { return std::ldexp(x, -e); });
  }
  // Only row and column s of the Gram matrix change.
  Eigen::VectorXd dots = g_.leftCols(size_).transpose() * g_.col(s);
  gram_.row(s).head(size_) = dots.transpose();
  gram_.col(s).head(size_) = dots;
  RefreshBasis();
}

void GradientArchive::Rescale() {
  int top = kZeroVectorExponent;
  for (int i = 0; i < size_; ++i) top = std::max(top, col_exp_[static_cast<size_t>(i)]);
  const int want = (top == kZeroVectorExponent || std::abs(top) <= kExponentRange) ? 0 : top;
  if (want == exponent_) return;
  // Powers of two scale exactly; entries pushed below the smallest double are negligible next to the top.
  // The Gram matrix is recomputed rather than scaled: entries that underflowed at the old scale are lost.
  const int shift = exponent_ - want;
  auto g = g_.leftCols(size_);
  g = g.unaryExpr([shift](double x) { return std::ldexp(x, shift); });
  gram_.topLeftCorner(size_, size_).noalias() = g.transpose() * g;
  exponent_ = want;
}

void GradientArchive::RefreshBasis() {
  // Pivoted Cholesky of the Gram matrix, G_p^T G_p = R^T R over the r columns picked in order of largest
  // residual norm, then U = G_p R^{-1}: k^3/3 flops instead of an eigendecomposition's ~9 k^3.
  const int m = size_;
  perm_.resize(static_cast<size_t>(m));
  residual_.resize(m);
  for (int i = 0; i < m; ++i) {
    perm_[static_cast<size_t>(i)] = i;
    residual_(i) = gram_(i, i);
  }
  const double top = m > 0 ? residual_.maxCoeff() : 0.0;
  r_factor_.setZero(m, m);
  int r = 0;
  if (std::isfinite(top) && top > 0.0) {
    for (; r < m; ++r) {
      int p = r;
      for (int i = r + 1; i < m; ++i) {
        if (residual_(i) > residual_(p)) p = i;
      }
      if (!(residual_(p) > kRankTolerance * top)) break;
      std::swap(perm_[static_cast<size_t>(r)], perm_[static_cast<size_t>(p)]);
      std::swap(residual_(r), residual_(p));
      r_factor_.col(r).head(r).swap(r_factor_.col(p).head(r));
      const double d = std::sqrt(residual_(r));
      r_factor_(r, r) = d;
      const int pr = perm_[static_cast<size_t>(r)];
      for (int i = r + 1; i < m; ++i) {
        const int pi = perm_[static_cast<size_t>(i)];
        const double v = (gram_(pr, pi) - r_factor_.col(r).head(r).dot(r_factor_.col(i).head(r))) / d;
        r_factor_(r, i) = v;
        residual_(i) -= v * v;
      }
    }
  }
  // C = P [R_11^{-1}; 0]: row perm[j] of C is row j of R_11^{-1}.
  coef_.setZero(m, r);
  if (r == 0) return;
  const Eigen::MatrixXd inv =
      r_factor_.topLeftCorner(r, r).triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(r, r));
  for (int j = 0; j < r; ++j) coef_.row(perm_[static_cast<size_t>(j)]) = inv.row(j);
}

Eigen::MatrixXd GradientArchive::Basis() const { return g_.leftCols(size_) * coef_; }

void GradientArchive::ProjectCoordinates(const Eigen::Ref<const Eigen::VectorXd>& v,
                                         Eigen::Ref<Eigen::VectorXd> out) const {
  out.noalias() = coef_.transpose() * (g_.leftCols(size_).transpose() * v);
}

void GradientArchive::SaveState(nlohmann::json* state) const {
  // The Gram matrix is saved as it is: rebuilding it would round differently from the incremental updates.
  std::vector<double> data(g_.data(), g_.data() + g_.size());
  std::vector<double> gram(gram_.data(), gram_.data() + gram_.size());
  *state = {{"n", g_.rows()}, {"capacity", g_.cols()}, {"size", size_},
            {"next", next_},  {"columns", data},       {"gram", gram}};
  // Written only when the estimates are scaled, so that ordinary states are as before.
  if (exponent_ != 0) (*state)["exponent"] = exponent_;
}

void GradientArchive::LoadState(const nlohmann::json& state) {
  const auto n = JsonInteger<Eigen::Index>(state.at("n"));
  const auto k = JsonInteger<Eigen::Index>(state.at("capacity"));
  if (n != g_.rows() || k != g_.cols()) {
    throw std::invalid_argument("GradientArchive: saved archive is " + std::to_string(n) + " x " +
                                std::to_string(k) + ", expected " + std::to_string(g_.rows()) + " x " +
                                std::to_string(g_.cols()));
  }
  const auto data = state.at("columns").get<std::vector<double>>();
  const auto gram = state.at("gram").get<std::vector<double>>();
  const int size = JsonInteger<int>(state.at("size"));
  const int next = JsonInteger<int>(state.at("next"));
  // An integer in range: get<int>() alone would truncate 2.5 to 2.
  int exponent = 0;
  if (state.contains("exponent")) {
    const nlohmann::json& saved = state.at("exponent");
    if (!IsSavedBinaryExponent(saved)) {
      throw std::invalid_argument("GradientArchive: saved exponent = " + saved.dump() + " is outside [" +
                                  std::to_string(kMinBinaryExponent) + ", " +
                                  std::to_string(kMaxBinaryExponent) + "] or not an integer");
    }
    exponent = saved.get<int>();
  }
  if (static_cast<Eigen::Index>(data.size()) != n * k || static_cast<Eigen::Index>(gram.size()) != k * k ||
      size < 0 || size > k || next < 0 || next >= k) {
    throw std::invalid_argument("GradientArchive: saved archive is inconsistent");
  }
  // The ring is written from slot 0 on: until it is full, the next slot is the first free one.
  if (size < k && next != size) {
    throw std::invalid_argument("GradientArchive: saved next = " + std::to_string(next) +
                                " must equal size = " + std::to_string(size) + " until the archive is full");
  }
  // Push takes finite estimates only, whose Gram matrix at the archive's scale is finite too; a non-finite
  // entry would make the basis, and every direction drawn from it, NaN.
  RequireFinite("GradientArchive: saved columns", data);
  RequireFinite("GradientArchive: saved gram", gram);
  g_ = Eigen::Map<const Eigen::MatrixXd>(data.data(), n, k);
  size_ = size;
  next_ = next;
  gram_ = Eigen::Map<const Eigen::MatrixXd>(gram.data(), k, k);
  exponent_ = exponent;
  for (int i = 0; i < k; ++i) {
    const int e = i < size ? LargestEntryExponent(g_.col(i)) : kZeroVectorExponent;
    col_exp_[static_cast<size_t>(i)] = e == kZeroVectorExponent ? e : e + exponent;
  }
  RefreshBasis();
}

void CheckArchiveMatchesObserved(const std::string& who, const GradientArchive& archive,
                                 std::int64_t observed) {
  const std::int64_t k = archive.capacity();
  if (archive.size() != std::min(observed, k) || archive.next() != observed % k) {
    throw std::invalid_argument(
        who + ": saved archive has size " + std::to_string(archive.size()) + " and next slot " +
        std::to_string(archive.next()) + " after observed = " + std::to_string(observed) +
        " estimates, expected size " + std::to_string(std::min(observed, k)) + " and next slot " +
        std::to_string(observed % k) + " (one push per observed estimate)");
  }
}

}  // namespace sges
