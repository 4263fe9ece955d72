// Eigen-decomposition of a diagonal matrix plus a rank-one term in O(N^2) (the secular equation).
#pragma once

#include <Eigen/Core>

namespace sges {

/// Computes the eigenpairs of diag(d) + rho z z^T for ascending d and rho >= 0, reusing its storage.
///
/// Near-zero components of z and near-equal entries of d are deflated (as LAPACK's dlaed2 does); the
/// other eigenvalues are the roots of the secular equation 1 + rho sum_j z_j^2 / (d_j - mu) = 0, found by
/// safeguarded Newton iteration on h(mu) = (d_o - mu) f(mu), which has no pole at the nearer endpoint d_o
/// of the root's interval (after Bunch, Nielsen & Sorensen 1978), with mu - d_j kept as
/// (d_o - d_j) + tau for accuracy. The eigenvectors come from the z recomputed by Loewner's formula, so
/// they are orthogonal to working precision (Gu & Eisenstat 1994). O(N^2) work against O(N^3) for a dense
/// solver; if a root fails to converge the dense solver is used instead.
class RankOneEigenSolver {
 public:
  /// Decomposes diag(d) + rho z z^T; returns false (leaving the results undefined) on invalid input:
  /// sizes differ, d not ascending, non-finite entries or rho < 0.
  bool Compute(const Eigen::Ref<const Eigen::VectorXd>& d, const Eigen::Ref<const Eigen::VectorXd>& z,
               double rho);
  /// Returns the eigenvalues in ascending order.
  Eigen::Map<const Eigen::VectorXd> values() const { return {values_.data(), n_}; }
  /// Returns the orthonormal eigenvectors, one per column, in the order of values().
  Eigen::Map<const Eigen::MatrixXd> vectors() const { return {vectors_.data(), n_, n_}; }
  /// Returns true if the last Compute used the dense fallback.
  bool used_dense_fallback() const { return dense_; }

 private:
  bool Secular(const Eigen::Ref<const Eigen::VectorXd>& d, const Eigen::Ref<const Eigen::VectorXd>& z,
               double rho);
  bool Dense(const Eigen::Ref<const Eigen::VectorXd>& d, const Eigen::Ref<const Eigen::VectorXd>& z,
             double rho);

  Eigen::Index n_ = 0;
  bool dense_ = false;
  // Grow-only storage; Eigen's allocator aligns it, so vectorised reductions over it do not depend on
  // where the heap happened to put it (which would break run-to-run bit-reproducibility).
  Eigen::VectorXd values_;   // n
  Eigen::VectorXd vectors_;  // n x n, column-major
  Eigen::VectorXd delta_;    // k x k: d_j - mu_i of the non-deflated block
};

/// Computes the eigenpairs of diag(d) + rho z z^T (see RankOneEigenSolver) into fresh storage.
bool RankOneUpdateEigen(const Eigen::Ref<const Eigen::VectorXd>& d,
                        const Eigen::Ref<const Eigen::VectorXd>& z, double rho, Eigen::VectorXd* values,
                        Eigen::MatrixXd* vectors);

}  // namespace sges
