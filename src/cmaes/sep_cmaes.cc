#include "sges/cmaes/sep_cmaes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sges/core/format.h"
#include "state_json.h"

namespace sges {

namespace {
// Ros & Hansen (2008): c_cov of the diagonal model is (n + 2) / 3 times that of the full one.
double SeparableScale(int n) { return (n + 2.0) / 3.0; }

// max c / min c, one O(n) pass; NaN if any variance is NaN (Eigen's min and max would pass it over or not).
double ConditionOf(const Eigen::VectorXd& c) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const double v : c) {
    if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi / lo;
}
}  // namespace

SepCmaes::SepCmaes(Eigen::VectorXd x0, const CmaesOptions& options)
    : CmaesBase("SepCmaes", std::move(x0), options, SeparableScale) {
  c_ = Eigen::VectorXd::Ones(dimension());
  d_ = Eigen::VectorXd::Ones(dimension());
}

void SepCmaes::Transform(const Eigen::MatrixXd& z, Eigen::MatrixXd* y) const {
  y->noalias() = d_.asDiagonal() * z;
}

void SepCmaes::Whiten(const Eigen::VectorXd& z, Eigen::VectorXd* out) const { *out = z; }

void SepCmaes::UpdateCovariance(const CovarianceUpdate& u) {
  c_ *= u.decay;
  c_.array() += u.c1 * u.p_c->array().square();
  const int lambda = static_cast<int>(u.order.size());
  for (int r = 0; r < lambda; ++r) {
    if (u.weight[r] != 0.0) c_.array() += u.weight[r] * u.y->col(u.order[r]).array().square();
  }
  d_ = c_.cwiseSqrt();
  condition_ = ConditionOf(c_);
}

void SepCmaes::SaveModel(nlohmann::json* model) const { *model = {{"c_diag", cmaes_internal::ToJson(c_)}}; }

void SepCmaes::LoadModel(const nlohmann::json& model, std::int64_t) {
  Eigen::VectorXd c = cmaes_internal::VectorFromJson(model, "c_diag", dimension(), who());
  // c' = decay c + c1 p_c^2 + sum_r w_r c z_r^2 with the negative w_r scaled by n / |z_r|^2 is at least
  // c_mu |sum of negative weights| c >= 0 (the tutorial's alpha_posdef bound, exact here as C is diagonal).
  // A variance can underflow to 0 (a flat objective drives it there), and it can overflow to +inf, after
  // which -inf and NaN follow (inf - inf): only a finite negative one is out of reach.
  for (int i = 0; i < dimension(); ++i) {
    if (c[i] < 0.0 && std::isfinite(c[i])) {
      throw std::invalid_argument(who() + ": saved c_diag[" + Str(i) + "] = " + Str(c[i]) +
                                  " must be >= 0 (a finite variance is never negative)");
    }
  }
  c_ = std::move(c);
  d_ = c_.cwiseSqrt();
  condition_ = ConditionOf(c_);
}

// y_i = sqrt(c_i) z_i: finite while c_i is, and a non-finite c_i never turns finite again.
bool SepCmaes::SampledFinitely(int i) const { return std::isfinite(c_[i]); }

}  // namespace sges
