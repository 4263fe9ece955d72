// The archive of the last k gradient estimates and an orthonormal basis of their span.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace sges {

/// A ring buffer G (n x k) of the last k estimates with an orthonormal basis U = G C of span(G).
///
/// The basis comes from a pivoted Cholesky factorisation of the k x k Gram matrix G^T G, which the
/// archive keeps up to date in O(nk) per push: with G_p the r columns picked in order of largest residual
/// norm and G_p^T G_p = R^T R, U = G_p R^{-1}, stopping where the residual falls below a relative
/// tolerance. That is the R of a column-pivoted thin QR of G (same span, rank-revealing), but it costs
/// O(nk + k^3) per iteration instead of O(nk^2), and U itself is never formed: callers multiply by G and C.
///
/// G is stored scaled by 2^-exponent(), a power of two chosen only when the largest entry leaves
/// [2^-kExponentRange, 2^kExponentRange] (otherwise 0): the Gram matrix of estimates of norm ~1e200 or
/// ~1e-200 would overflow or underflow and lose the basis. Scaling by a power of two is exact, so U is the
/// same, bit for bit, as without it.
class GradientArchive {
 public:
  /// Creates an empty archive for vectors of length n holding at most capacity of them.
  GradientArchive(int n, int capacity);

  /// Adds g (n, finite), replacing the oldest estimate when full, and refreshes the basis; throws
  /// std::invalid_argument (the archive unchanged) if g has another size or a non-finite entry.
  void Push(const Eigen::Ref<const Eigen::VectorXd>& g);
  /// Returns how many estimates are stored.
  int size() const { return size_; }
  /// Returns the capacity k.
  int capacity() const { return static_cast<int>(g_.cols()); }
  /// Returns the slot the next push writes: size() until the archive is full, then the oldest column's.
  int next() const { return next_; }
  /// Returns true once capacity estimates have been pushed.
  bool full() const { return size_ == capacity(); }
  /// Returns the stored estimates times 2^-exponent(), one per column (only the first size() are used).
  const Eigen::MatrixXd& columns() const { return g_; }
  /// Returns the binary exponent e with columns() = 2^-e times the estimates (0 unless they are extreme).
  int exponent() const { return exponent_; }
  /// Returns the rank r of the archive (the number of basis vectors).
  int rank() const { return static_cast<int>(coef_.cols()); }
  /// Returns C (size() x r) with U = columns().leftCols(size()) * C orthonormal.
  const Eigen::MatrixXd& coefficients() const { return coef_; }
  /// Forms U (n x r) explicitly; O(n k r), meant for tests and diagnostics.
  Eigen::MatrixXd Basis() const;
  /// Writes U^T v (r) into out using only G and C.
  void ProjectCoordinates(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Relative squared residual norm below which a column is treated as lying in the span of the others.
  static constexpr double kRankTolerance = 1e-10;
  /// Largest binary exponent of the entries kept unscaled: (2^300)^2 times n stays far from overflow.
  static constexpr int kExponentRange = 300;

  /// Writes the archive (estimates, ring position) to state.
  void SaveState(nlohmann::json* state) const;
  /// Restores what SaveState wrote; throws std::invalid_argument if the sizes differ, the ring position
  /// does not fit the size, an entry is not finite or the exponent is out of range.
  void LoadState(const nlohmann::json& state);

 private:
  void RefreshBasis();
  // Sets exponent_ from the columns' exponents, rescaling the stored columns and Gram matrix if it moves.
  void Rescale();

  Eigen::MatrixXd g_;         // n x k ring buffer
  Eigen::MatrixXd gram_;      // k x k, G^T G over the used columns
  Eigen::MatrixXd coef_;      // size x r
  Eigen::MatrixXd r_factor_;  // Cholesky factor of the pivoted Gram matrix (scratch)
  Eigen::VectorXd residual_;  // squared residual norms of the unpicked columns (scratch)
  std::vector<int> perm_;     // pivot order (scratch)
  std::vector<int> col_exp_;  // binary exponent of each stored estimate's largest entry (unscaled)
  int exponent_ = 0;          // g_ and gram_ hold 2^-exponent_ and 4^-exponent_ times the true values
  int size_ = 0;
  int next_ = 0;  // slot the next push writes
};

/// Throws std::invalid_argument naming who unless archive holds what observed pushes into an empty one
/// leave: min(observed, capacity) columns, the next slot at observed mod capacity (the guided samplers push
/// exactly one estimate per observed iteration into their archive).
void CheckArchiveMatchesObserved(const std::string& who, const GradientArchive& archive,
                                 std::int64_t observed);

}  // namespace sges
