// CMA-ES with a full covariance matrix and pycma-style lazy eigendecomposition.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "sges/cmaes/cmaes_base.h"
#include "sges/eval/thread_pool.h"

namespace sges {

/// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772) with its default parameters.
///
/// The model keeps C (lower triangle), and B, D with C = B D^2 B^T from the last eigendecomposition. Samples
/// are y = B D z (one n x n by n x lambda product per iteration). C is updated every iteration by one
/// symmetric rank-(lambda + 1) update of its lower triangle (p_c and the weighted y's); B and D are
/// recomputed only when eigen_gap iterations have passed since the last decomposition (default min(lambda, n)
/// / (c1 + c_mu) / n / 10), and reused otherwise. Memory is three n x n matrices; use SepCmaes for large n.
///
///   @article{hansen2016cma, title={The {CMA} Evolution Strategy: A Tutorial}, author={Hansen, Nikolaus},
///            journal={arXiv:1604.00772}, year={2016}}
class Cmaes final : public CmaesBase {
 public:
  /// Builds the strategy at x0; throws std::invalid_argument on invalid options or x0.
  Cmaes(Eigen::VectorXd x0, const CmaesOptions& options);

  std::string name() const override { return "cmaes"; }

  /// Returns the covariance matrix C (n x n, symmetric: mirrored from the stored lower triangle).
  Eigen::MatrixXd covariance() const;
  /// Returns B of the last eigendecomposition (n x n, orthonormal columns; identity before the first one).
  const Eigen::MatrixXd& eigenvectors() const { return b_; }
  /// Returns the diagonal of C (n): the current variances of the coordinates.
  Eigen::VectorXd variances() const { return c_.diagonal(); }
  /// Returns D of the last eigendecomposition: the square roots of C's eigenvalues (n).
  const Eigen::VectorXd& axis_lengths() const { return d_; }
  /// Returns the number of eigendecompositions done so far.
  std::int64_t eigen_count() const { return eigen_count_; }
  /// Returns the iteration of the last eigendecomposition (0 before the first one).
  std::int64_t eigen_iteration() const { return eigen_iteration_; }
  /// Returns the resolved gap between eigendecompositions, in iterations.
  double eigen_gap() const { return eigen_gap_; }
  /// Returns (max D / min D)^2 of the last eigendecomposition, whose eigenvalues are floored at 1e-20 of the
  /// largest (so at most 1e20); 1 before the first one. Measured at no cost beyond the decomposition's.
  double condition_number() const override { return condition_; }

 protected:
  void Transform(const Eigen::MatrixXd& z, Eigen::MatrixXd* y) const override;
  void Whiten(const Eigen::VectorXd& z, Eigen::VectorXd* out) const override;
  void UpdateCovariance(const CovarianceUpdate& update) override;
  void EndIteration(std::int64_t completed) override;
  void SaveModel(nlohmann::json* model) const override;
  void LoadModel(const nlohmann::json& model, std::int64_t iteration) override;
  bool SampledFinitely(int i) const override;
  std::int64_t condition_iteration() const override { return eigen_iteration_; }

 private:
  // Recomputes B, D and B D from the lower triangle of C, and the condition number from D.
  void Decompose();
  // Runs body(block) for block in [0, count), on the pool if there is one. The blocking of every product
  // is fixed by n alone, so the results do not depend on the number of threads.
  void ForBlocks(int count, const std::function<void(int)>& body) const;

  double eigen_gap_;
  Eigen::MatrixXd c_;          // n x n, only the lower triangle is meaningful
  Eigen::MatrixXd b_;          // n x n eigenvectors
  Eigen::VectorXd d_;          // n, sqrt of the eigenvalues
  Eigen::MatrixXd bd_;         // n x n, B diag(D)
  bool b_is_identity_ = true;  // B = I (before the first decomposition): sample with D alone
  std::int64_t eigen_iteration_ = 0;
  std::int64_t eigen_count_ = 0;
  double condition_ = 1.0;  // (max D / min D)^2, a function of D (so restored with it)
  // Scratch.
  Eigen::MatrixXd samples_, weighted_;  // n x k factors of the update U V^T
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  std::unique_ptr<ThreadPool> pool_;  // null for one thread
};

}  // namespace sges
