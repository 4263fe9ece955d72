// sep-CMA-ES: CMA-ES restricted to a diagonal covariance matrix, O(n lambda) per iteration.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "sges/cmaes/cmaes_base.h"

namespace sges {

/// sep-CMA-ES (Ros & Hansen, PPSN 2008): the CMA-ES loop with C = diag(c), samples y = sqrt(c) * z.
///
/// The update of C keeps only its diagonal; c1 and c_mu are the tutorial's multiplied by (n + 2) / 3, as in
/// the paper, which makes the diagonal learn about n times faster than a full C would. The weights,
/// paths and step-size rule are those of Cmaes (CmaesBase). Memory and time per iteration are O(n lambda).
///
///   @inproceedings{ros2008simple, title={A Simple Modification in {CMA-ES} Achieving Linear Time and Space
///                  Complexity}, author={Ros, Raymond and Hansen, Nikolaus}, booktitle={PPSN X}, year={2008}}
class SepCmaes final : public CmaesBase {
 public:
  /// Builds the strategy at x0; throws std::invalid_argument on invalid options or x0 (eigen_gap is unused).
  SepCmaes(Eigen::VectorXd x0, const CmaesOptions& options);

  std::string name() const override { return "sep-cmaes"; }

  /// Returns the diagonal of C (n).
  const Eigen::VectorXd& variances() const { return c_; }
  /// Returns max c / min c of the current variances (C is diagonal: they are its eigenvalues); +inf once a
  /// variance underflows to 0 or overflows, NaN if one is NaN or all are 0 or all infinite.
  double condition_number() const override { return condition_; }

 protected:
  void Transform(const Eigen::MatrixXd& z, Eigen::MatrixXd* y) const override;
  void Whiten(const Eigen::VectorXd& z, Eigen::VectorXd* out) const override;
  void UpdateCovariance(const CovarianceUpdate& update) override;
  void SaveModel(nlohmann::json* model) const override;
  void LoadModel(const nlohmann::json& model, std::int64_t iteration) override;
  bool SampledFinitely(int i) const override;
  std::int64_t condition_iteration() const override { return iteration(); }

 private:
  Eigen::VectorXd c_;       // n, diagonal of C
  Eigen::VectorXd d_;       // n, sqrt(c_)
  double condition_ = 1.0;  // max c / min c, a function of c (so restored with it)
};

}  // namespace sges
