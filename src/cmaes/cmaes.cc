#include "sges/cmaes/cmaes.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "state_json.h"

namespace sges {

namespace {
double FullScale(int) { return 1.0; }

// (max D / min D)^2: the ratio of C's largest eigenvalue to its smallest, as pycma compares it. NaN for a D
// of zeros, which no decomposition gives (its eigenvalues are floored at 1e-20 of a largest one > 0).
double ConditionOf(const Eigen::VectorXd& d) {
  const double ratio = d.maxCoeff() / d.minCoeff();
  return ratio * ratio;
}
}  // namespace

Cmaes::Cmaes(Eigen::VectorXd x0, const CmaesOptions& options)
    : CmaesBase("Cmaes", std::move(x0), options, FullScale) {
  const int n = dimension();
  const CmaesParameters& p = parameters();
  // lambda / (c1 + c_mu) / n / 10, at most 1 / (c1 + c_mu) / 10: C changes by about gap (c1 + c_mu), and more
  // than ~10% between decompositions makes the negative weights' whitening by the old B and D wrong enough
  // to turn C indefinite (n = 3, lambda = 20 on |x_0|: after 6 iterations at condition number 68).
  eigen_gap_ =
      options.eigen_gap > 0.0 ? options.eigen_gap : std::min(p.lambda, n) / (p.c1 + p.c_mu) / n / 10.0;
  c_ = Eigen::MatrixXd::Identity(n, n);
  b_ = Eigen::MatrixXd::Identity(n, n);
  d_ = Eigen::VectorXd::Ones(n);
  bd_ = Eigen::MatrixXd::Identity(n, n);
  if (options.threads > 1) pool_ = std::make_unique<ThreadPool>(options.threads);
}

void Cmaes::ForBlocks(int count, const std::function<void(int)>& body) const {
  if (pool_) {
    pool_->ParallelFor(count, [&](int, int block) { body(block); });
  } else {
    for (int block = 0; block < count; ++block) body(block);
  }
}

void Cmaes::Transform(const Eigen::MatrixXd& z, Eigen::MatrixXd* y) const {
  if (b_is_identity_) {
    y->noalias() = d_.asDiagonal() * z;
  } else {
    // y = B D z by blocks of kRows rows of B D.
    constexpr int kRows = 256;
    const int n = dimension();
    ForBlocks((n + kRows - 1) / kRows, [&](int block) {
      const int r0 = block * kRows, h = std::min(kRows, n - r0);
      y->middleRows(r0, h).noalias() = bd_.middleRows(r0, h) * z;
    });
  }
}

void Cmaes::Whiten(const Eigen::VectorXd& z, Eigen::VectorXd* out) const {
  // C^{-1/2} B D z = B D^{-1} B^T B D z = B z.
  if (b_is_identity_) {
    *out = z;
  } else {
    out->noalias() = b_ * z;
  }
}

void Cmaes::UpdateCovariance(const CovarianceUpdate& u) {
  const int n = dimension();
  const int lambda = static_cast<int>(u.order.size());
  int k = u.c1 > 0.0 ? 1 : 0;
  for (int r = 0; r < lambda; ++r) k += u.weight[r] != 0.0;
  // C += U V^T with U = [p_c, y_r...] and V = [c1 p_c, weight_r y_r...].
  samples_.resize(n, k);
  weighted_.resize(n, k);
  int col = 0;
  if (u.c1 > 0.0) {
    samples_.col(col) = *u.p_c;
    weighted_.col(col++) = u.c1 * *u.p_c;
  }
  for (int r = 0; r < lambda; ++r) {
    if (u.weight[r] == 0.0) continue;
    samples_.col(col) = u.y->col(u.order[r]);
    weighted_.col(col++) = u.weight[r] * u.y->col(u.order[r]);
  }
  // The lower triangle by panels of kPanel columns, each scaled by decay and then updated by one general
  // product (diagonal blocks are computed whole; their upper parts are never read). Eigen's
  // selfadjointView().rankUpdate is about 3x slower at n = 1000, lambda = 100.
  constexpr int kPanel = 64;
  ForBlocks((n + kPanel - 1) / kPanel, [&](int panel) {
    const int j0 = panel * kPanel, w = std::min(kPanel, n - j0);
    for (int j = j0; j < j0 + w; ++j) c_.col(j).tail(n - j) *= u.decay;
    c_.block(j0, j0, n - j0, w).noalias() +=
        samples_.bottomRows(n - j0) * weighted_.middleRows(j0, w).transpose();
  });
}

void Cmaes::EndIteration(std::int64_t completed) {
  if (static_cast<double>(completed - eigen_iteration_) >= eigen_gap_) {
    Decompose();
    eigen_iteration_ = completed;
  }
}

void Cmaes::Decompose() {
  solver_.compute(c_, Eigen::ComputeEigenvectors);  // reads the lower triangle only
  if (solver_.info() != Eigen::Success) return;     // keep the old B and D
  const Eigen::VectorXd& ev = solver_.eigenvalues();
  if (!(ev.maxCoeff() > 0.0) || !ev.allFinite()) return;
  const double min_eigenvalue = ev.maxCoeff() * 1e-20;  // guards sqrt against rounding below zero
  b_ = solver_.eigenvectors();
  d_ = ev.cwiseMax(min_eigenvalue).cwiseSqrt();
  bd_.noalias() = b_ * d_.asDiagonal();
  b_is_identity_ = false;
  condition_ = ConditionOf(d_);
  ++eigen_count_;
}

Eigen::MatrixXd Cmaes::covariance() const { return c_.selfadjointView<Eigen::Lower>(); }

void Cmaes::SaveModel(nlohmann::json* model) const {
  using cmaes_internal::ToJson;
  *model = {{"c_lower", cmaes_internal::LowerToJson(c_)},
            {"b_is_identity", b_is_identity_},
            {"d", ToJson(d_)},
            {"eigen_iteration", eigen_iteration_},
            {"eigen_count", eigen_count_}};
  if (!b_is_identity_) {
    (*model)["b"] = std::vector<double>(b_.data(), b_.data() + b_.size());
  }
}

void Cmaes::LoadModel(const nlohmann::json& model, std::int64_t iteration) {
  const int n = dimension();
  // C is stored as its lower triangle, the only part any update writes or any read uses: symmetric by
  // construction. Its entries are not checked: a run can make C indefinite, through rounding once its
  // condition number passes ~1e16 (a negative diagonal entry after 175 iterations of f = |x_0| in dimension
  // 3, seed 1) or with a user's long eigen_gap, and later infinite; Decompose then keeps the last B and D.
  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(n, n);
  cmaes_internal::LowerFromJson(model, "c_lower", who(), &c);
  Eigen::VectorXd d = cmaes_internal::VectorFromJson(model, "d", n, who());
  const bool identity = model.at("b_is_identity").get<bool>();
  Eigen::MatrixXd b =
      identity ? Eigen::MatrixXd::Identity(n, n) : cmaes_internal::MatrixFromJson(model, "b", n, who());
  // D is 1 or the square root of the (finite, floored at 0) eigenvalues of a decomposition that succeeded.
  for (int i = 0; i < n; ++i) {
    if (!(d[i] >= 0.0) || !std::isfinite(d[i])) {
      throw std::invalid_argument(who() + ": saved d[" + Str(i) + "] = " + Str(d[i]) +
                                  " must be a finite number >= 0");
    }
  }
  // B holds the eigenvectors of such a decomposition: finite, with columns of norm 1 to rounding (Eigen's
  // are orthonormal to a few ulps times n; the bound leaves room for any n whose C fits in memory).
  constexpr double kUnitNormTolerance = 1e-6;
  if (!identity) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(b(i, j))) {
          throw std::invalid_argument(who() + ": saved b(" + Str(i) + ", " + Str(j) + ") = " + Str(b(i, j)) +
                                      " must be finite (an eigenvector entry)");
        }
      }
      const double norm = b.col(j).norm();
      if (!(std::abs(norm - 1.0) <= kUnitNormTolerance)) {
        throw std::invalid_argument(who() + ": saved b column " + Str(j) + " has norm " + Str(norm) +
                                    ", an eigenvector's is 1");
      }
    }
  }
  const auto eigen_iteration = JsonCounter(model.at("eigen_iteration"));
  const auto eigen_count = JsonCounter(model.at("eigen_count"));
  if (eigen_iteration < 0) {
    throw std::invalid_argument(who() + ": saved eigen_iteration = " + Str(eigen_iteration) +
                                " must be >= 0");
  }
  if (eigen_count < 0) {
    throw std::invalid_argument(who() + ": saved eigen_count = " + Str(eigen_count) + " must be >= 0");
  }
  // A decomposition is tried at the end of an iteration, at most once per iteration, and eigen_iteration is
  // the last iteration count one was tried at; B and D are replaced, and counted, only together.
  if (eigen_iteration > iteration) {
    throw std::invalid_argument(who() + ": saved eigen_iteration = " + Str(eigen_iteration) +
                                " must be <= iteration = " + Str(iteration));
  }
  if (eigen_count > eigen_iteration) {
    throw std::invalid_argument(who() + ": saved eigen_count = " + Str(eigen_count) +
                                " must be <= eigen_iteration = " + Str(eigen_iteration) +
                                " (one decomposition per iteration at most)");
  }
  if (identity != (eigen_count == 0)) {
    throw std::invalid_argument(who() + ": saved b_is_identity = " + (identity ? "true" : "false") +
                                " with eigen_count = " + Str(eigen_count) +
                                ": B is the identity exactly until the first decomposition");
  }
  for (int i = 0; identity && i < n; ++i) {
    if (d[i] != 1.0) {
      throw std::invalid_argument(who() + ": saved d[" + Str(i) + "] = " + Str(d[i]) +
                                  " must be 1 before the first decomposition (b_is_identity = true)");
    }
  }
  c_ = std::move(c);
  b_ = std::move(b);
  d_ = std::move(d);
  b_is_identity_ = identity;
  if (identity) {
    bd_ = Eigen::MatrixXd::Identity(n, n);
  } else {
    bd_.noalias() = b_ * d_.asDiagonal();
  }
  eigen_iteration_ = eigen_iteration;
  eigen_count_ = eigen_count;
  condition_ = ConditionOf(d_);
}

// y = B D z with B and D from a decomposition whose eigenvalues were finite: every entry is finite.
bool Cmaes::SampledFinitely(int) const { return true; }

}  // namespace sges
