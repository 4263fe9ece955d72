// ASEBO's exponentially decayed covariance of past gradient estimates, kept in factored form.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json_fwd.hpp>

namespace sges {

class RankOneEigenSolver;

/// C_t = decay C_{t-1} + (1 - decay) g_t g_t^T, C_0 = 0, kept as its eigen-decomposition Q diag(d) Q^T.
///
/// C is never formed as n x n. Q = B R, where B (n x m0) has orthonormal columns that only grow (each
/// push appends at most the normalised part of g outside span(B)) and R (m0 x m) has orthonormal
/// columns; d (m) holds the eigenvalues in ascending order. A push turns
/// decay diag(d) + (1 - decay) w w^T, with w = [Q^T g; |g - Q Q^T g|], into its eigenpairs with the
/// O(m^2) secular-equation solver (RankOneEigenSolver) and rotates R, so it costs O(n m0 + m0 m^2)
/// instead of the O(n^3) of decomposing C; B is compacted to Q (R = I) once m0 exceeds m + 16.
///
/// Truncation: after each push the smallest eigenvalues are dropped while the decayed sum of everything
/// dropped so far, E_t = decay E_{t-1} + (dropped now), stays at most truncation * trace(C_t), and while
/// more than min_rank positive eigenvalues remain (non-positive ones, rounding noise, always go). E_t bounds
/// the trace norm of C_t minus the kept part, so every cumulative explained-variance fraction
/// (sum of the top j eigenvalues over the trace) is within truncation of the exact one (Ky Fan), and the
/// kept rank settles near k ln(1 / truncation) for decay = 1 - 1/k instead of growing with t.
/// trace() is the exact trace of the recursion, dropped mass included.
///
/// The eigenvalues, trace and dropped mass are kept as 4^-exponent() times the true values, and each
/// estimate is pushed as 2^-exponent() g. The exponent is 0 unless the larger of the largest entry of g and
/// the root of the trace leaves [2^-kExponentRange, 2^kExponentRange] (it is then that one's binary
/// exponent): the squared norms of estimates of norm ~1e200 or ~1e-200 overflow or underflow and lose the
/// eigenpairs, and the secular solver, which squares reciprocals of eigenvalue differences, loses accuracy
/// well before that. Every quantity derived (shares of the trace, eigenvectors, coordinates) is a ratio, and
/// a power of two scales exactly, so they are the same, bit for bit, as for the estimates at norm ~1.
class DecayedCovariance {
 public:
  /// Creates an empty covariance for vectors of length n; decay in [0, 1), truncation in [0, 1). Truncation
  /// never leaves fewer than min_rank eigenpairs with a positive eigenvalue.
  DecayedCovariance(int n, double decay, double truncation, int min_rank = 0);

  /// Applies C <- decay C + (1 - decay) g g^T; throws std::invalid_argument on a wrong size or non-finite g.
  void Push(const Eigen::Ref<const Eigen::VectorXd>& g);
  /// Returns the dimension n.
  int dimension() const { return n_; }
  /// Returns the number of estimates pushed.
  std::int64_t pushes() const { return pushes_; }
  /// Returns the rank m of the kept part (the number of stored eigenpairs).
  int rank() const { return static_cast<int>(d_.size()); }
  /// Returns the kept eigenvalues in ascending order (m), times 4^-exponent().
  const Eigen::VectorXd& eigenvalues() const { return d_; }
  /// Returns the exact trace of C (the total variance), times 4^-exponent().
  double trace() const { return trace_; }
  /// Returns the decayed mass removed by truncation (a bound on the trace norm of the error), times
  /// 4^-exponent().
  double dropped() const { return dropped_; }
  /// Returns the binary exponent e with eigenvalues(), trace() and dropped() 4^-e times the true values.
  int exponent() const { return exponent_; }
  /// Returns the number of columns of B in use (m0); for diagnostics.
  int stored_columns() const { return m0_; }
  /// Returns the smallest j with (top j eigenvalues) >= threshold * trace(), or rank() if none.
  int ComponentsFor(double threshold) const;

  /// Writes U_r^T v (r x v.cols()) into coords, U_r the eigenvectors of the r largest eigenvalues.
  void TopCoordinates(int r, const Eigen::Ref<const Eigen::MatrixXd>& v, Eigen::MatrixXd* coords) const;
  /// Adds U_r coords (n x coords.cols()) to out, with the columns of U_r in the order of TopCoordinates.
  void AddTopCombination(int r, const Eigen::Ref<const Eigen::MatrixXd>& coords,
                         Eigen::Ref<Eigen::MatrixXd> out) const;
  /// Returns U_r (n x r) explicitly, columns by descending eigenvalue; for tests and diagnostics.
  Eigen::MatrixXd TopEigenvectors(int r) const;
  /// Returns the kept part Q diag(d) Q^T times 4^-exponent() as a dense n x n matrix; O(n^2 m), for tests
  /// at small n only.
  Eigen::MatrixXd ToDense() const;
  /// Returns false if the last push's eigen-update failed (the covariance was then left unchanged).
  bool healthy() const { return healthy_; }

  /// Largest |binary exponent| of the estimates' entries and the trace's root kept unscaled. Not the
  /// GradientArchive's 300: with eigenvalues near 2^600 the secular solver's squared reciprocals leave
  /// double's range (a history growing 2^20 a push lost orthogonality to 7e-11 at norm 2^280).
  static constexpr int kExponentRange = 100;

  /// Writes the state (factors, traces, counters, and the exponent if it is not 0).
  void SaveState(nlohmann::json* state) const;
  /// Restores what SaveState wrote, all or nothing; throws std::invalid_argument (the covariance left as it
  /// was) if the document is malformed, the sizes or settings differ, or a count, sum or exponent is one no
  /// run makes.
  void LoadState(const nlohmann::json& state);

 private:
  // The eigen-solver of Push, owned through a pointer so that its header stays internal (not installed),
  // and copied with the covariance.
  class Solver {
   public:
    Solver();
    Solver(const Solver& other);
    Solver& operator=(const Solver& other);
    Solver(Solver&& other) noexcept;
    Solver& operator=(Solver&& other) noexcept;
    ~Solver();
    RankOneEigenSolver* operator->() const { return solver_.get(); }

   private:
    std::unique_ptr<RankOneEigenSolver> solver_;  // null only once moved from
  };

  Eigen::Map<const Eigen::MatrixXd> R() const { return {r_.data(), m0_, rank()}; }
  void CheckRank(int r) const;
  void Compact();
  // The binary exponent of the root of the true trace; kZeroVectorExponent if the trace is 0 or not finite.
  int StateExponent() const;
  // Sets exponent_ from g's exponent and StateExponent(), rescaling d_, trace_ and dropped_ if it moves.
  void Rescale(int g_exponent);
  // Push of g already times 2^-exponent_.
  void PushScaled(const Eigen::Ref<const Eigen::VectorXd>& g);

  int n_;
  double decay_;
  double truncation_;
  int min_rank_;
  // Storage whose size changes by one every push only grows, and is Eigen-allocated (aligned), so that
  // vectorised reductions over it round the same way in every run.
  Eigen::MatrixXd b_;  // n x capacity; the first m0_ columns are B
  int m0_ = 0;         // columns of B in use
  Eigen::VectorXd r_;  // R, m0 x m column-major
  Eigen::VectorXd d_;  // m eigenvalues, ascending
  double trace_ = 0.0;
  double dropped_ = 0.0;
  std::int64_t pushes_ = 0;
  bool healthy_ = true;
  int exponent_ = 0;  // d_, trace_ and dropped_ hold 4^-exponent_ times the true values
  // Scratch of Push, kept so that the sizes changing by one each push cost no allocation.
  Solver solver_;
  Eigen::VectorXd r_ext_;
  Eigen::VectorXd resid_;
  Eigen::VectorXd scaled_;  // g times 2^-exponent_, when that is not 0
};

}  // namespace sges
