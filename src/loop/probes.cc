#include "sges/loop/probes.h"

#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include "sges/core/binary_exponent.h"
#include "sges/core/format.h"
#include "sges/loop/loop.h"

namespace sges {

double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double na = a.norm(), nb = b.norm();
  if (na > 0.0 && nb > 0.0) {
    const double cosine = a.dot(b) / (na * nb);
    if (std::isfinite(cosine)) return cosine;
  }
  // The norms or the dot product left double's range (a gradient of 1e160 at n = 1000, or of 1e-170): each
  // vector scaled by the power of two that brings its largest entry to [1/2, 1), which is exact. Only then,
  // so that ordinary runs keep their history bit for bit.
  const int ea = LargestEntryExponent(a), eb = LargestEntryExponent(b);
  if (!a.allFinite() || !b.allFinite() || ea == kZeroVectorExponent || eb == kZeroVectorExponent)
    return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd sa = a.unaryExpr([ea](double x) { return std::ldexp(x, -ea); });
  const Eigen::VectorXd sb = b.unaryExpr([eb](double x) { return std::ldexp(x, -eb); });
  return sa.dot(sb) / (sa.norm() * sb.norm());
}

std::optional<Stop> CosineMonitor::BeforeIteration(const Loop& loop) {
  const Objective& f = loop.objective();
  if (!f.has_gradient()) return std::nullopt;
  true_gradient_.resize(f.dimension());
  const std::int64_t t = loop.strategy().iteration();
  try {
    f.Gradient(loop.strategy().current(), true_gradient_);
  } catch (const std::exception& e) {
    throw RunError("objective's gradient threw at iteration " + Str(t) + " (" + e.what() + ")", t,
                   loop.result().evaluations, loop.result());
  }
  return std::nullopt;
}

void CosineMonitor::Fill(const Loop& loop, IterationRecord* row) {
  const StrategyInfo info = loop.strategy().info();
  if (loop.objective().has_gradient() && info.estimate) row->cosine = Cosine(*info.estimate, true_gradient_);
}

std::optional<Stop> VarianceProbe::BeforeIteration(const Loop& loop) {
  variance_ = std::numeric_limits<double>::quiet_NaN();
  if (!strategy_->has_estimator() || strategy_->iteration() % every_ != 0) return std::nullopt;
  estimates_.clear();
  for (int r = 0; r < repeats_; ++r) {
    const CandidateBatch& probe = strategy_->AskProbe(r);
    loop.EvaluateUncounted(probe, &values_);
    estimates_.push_back(strategy_->ProbeEstimate(values_));
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(strategy_->dimension());
  for (const auto& g : estimates_) mean += g;
  mean /= static_cast<double>(estimates_.size());
  double sum = 0.0;
  for (const auto& g : estimates_) sum += (g - mean).squaredNorm();
  variance_ = sum / static_cast<double>(estimates_.size() - 1);
  return std::nullopt;
}

}  // namespace sges
