#include "sges/cmaes/restart_stop_rules.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Four significant digits, for the sentences of the rules.
std::string Short(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}

// The median of the entries [first, first + count) of d (the mean of the two middle ones for an even count).
double MedianOf(const std::deque<double>& d, std::size_t first, std::size_t count) {
  std::vector<double> v(d.begin() + static_cast<std::ptrdiff_t>(first),
                        d.begin() + static_cast<std::ptrdiff_t>(first + count));
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(count / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (count % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(v.begin(), mid);
  return lower + (upper - lower) / 2.0;  // +inf stays +inf (inf - inf does not occur: lower <= upper)
}

// Reads a saved history value: a number, or null for +inf (what JSON text makes of it).
double HistoryValue(const nlohmann::json& j) {
  if (j.is_null()) return kInf;
  return j.get<double>();
}

}  // namespace

RestartStopRules::RestartStopRules(int n, int lambda, double sigma0)
    : n_(n), lambda_(lambda), sigma0_(sigma0) {
  if (n < 1 || lambda < 2 || !(sigma0 > 0.0)) {
    throw std::invalid_argument("RestartStopRules: n = " + Str(n) + ", lambda = " + Str(lambda) +
                                ", sigma0 = " + Str(sigma0) + " (expected n >= 1, lambda >= 2, sigma0 > 0)");
  }
}

double RestartStopRules::max_iterations() const {
  return 100.0 + 50.0 * (n_ + 3.0) * (n_ + 3.0) / std::sqrt(static_cast<double>(lambda_));
}

int RestartStopRules::history_length() const { return 10 + static_cast<int>(std::ceil(30.0 * n_ / lambda_)); }

std::int64_t RestartStopRules::stagnation_window(std::int64_t t) const {
  const auto least = static_cast<std::int64_t>(120 + std::ceil(30.0 * n_ / lambda_));
  const auto share = static_cast<std::int64_t>(std::ceil(0.2 * static_cast<double>(t)));
  return std::min<std::int64_t>(std::max(share, least), kMaxStagnationWindow);
}

int RestartStopRules::equal_rank() const { return static_cast<int>(std::ceil(0.1 + lambda_ / 4.0)); }

void RestartStopRules::Record(std::span<const double> values) {
  if (static_cast<int>(values.size()) != lambda_) {
    throw std::invalid_argument("RestartStopRules::Record: got " + Str(static_cast<int>(values.size())) +
                                " values for lambda = " + Str(lambda_));
  }
  std::vector<double> sorted(values.begin(), values.end());
  for (double& v : sorted) {
    if (!std::isfinite(v)) v = kInf;
  }
  std::sort(sorted.begin(), sorted.end());
  best_.push_back(sorted[0]);
  median_.push_back(sorted[static_cast<std::size_t>(lambda_ / 2)]);
  equal_.push_back(sorted[0] == sorted[static_cast<std::size_t>(equal_rank() - 1)]);
  ++t_;
  Trim();
}

void RestartStopRules::Trim() {
  const auto keep = static_cast<std::size_t>(std::min(t_, stagnation_window(t_)));
  while (best_.size() > keep) best_.pop_front();
  while (median_.size() > keep) median_.pop_front();
  while (equal_.size() > static_cast<std::size_t>(n_)) equal_.pop_front();
}

std::string RestartStopRules::Reason(const CmaesRunView& run) const {
  const Eigen::VectorXd& m = *run.mean;
  const double sigma = run.sigma;
  if (static_cast<double>(t_) >= max_iterations()) {
    return "maxiter: " + Str(t_) +
           " iterations >= 100 + 50 (n + 3)^2 / sqrt(lambda) = " + Short(max_iterations());
  }
  const int length = history_length();
  if (t_ >= length) {
    const auto first = best_.end() - length;
    const auto [lo, hi] = std::minmax_element(first, best_.end());
    const double span = *hi - *lo;
    if (span < kTolHistFun) {
      return "tolhistfun: the best values of the last " + Str(length) + " iterations span " + Short(span) +
             " < " + Short(kTolHistFun);
    }
  }
  if (t_ >= n_) {
    const auto equal = std::count(equal_.begin(), equal_.end(), true);
    if (3 * equal > n_) {
      return "equalfunvals: in " + Str(static_cast<std::int64_t>(equal)) + " of the last " + Str(n_) +
             " iterations the best value equalled the one of rank " + Str(equal_rank()) +
             " (more than a third)";
    }
  }
  const double tolx = kTolX * sigma0_;
  bool small = true;
  for (Eigen::Index i = 0; i < m.size() && small; ++i) {
    small = sigma * std::max(std::fabs((*run.p_c)[i]), std::sqrt(run.variances[i])) < tolx;
  }
  if (small) {
    return "tolx: sigma max(|p_c,i|, sqrt(C_ii)) < 1e-12 sigma0 = " + Short(tolx) + " in every coordinate";
  }
  const double d_max = run.axis_lengths.maxCoeff();
  if (sigma / sigma0_ > kTolUpSigma * d_max) {
    return "tolupsigma: sigma / sigma0 = " + Short(sigma / sigma0_) +
           " > 1e20 max D = " + Short(kTolUpSigma * d_max);
  }
  const std::int64_t window = stagnation_window(t_);
  if (t_ >= window) {
    const auto w = static_cast<std::size_t>(window);
    const auto part = static_cast<std::size_t>(0.3 * static_cast<double>(window));
    const bool best_stalls = MedianOf(best_, w - part, part) >= MedianOf(best_, 0, part);
    const bool median_stalls = MedianOf(median_, w - part, part) >= MedianOf(median_, 0, part);
    if (best_stalls && median_stalls) {
      return "stagnation: over the last " + Str(window) +
             " iterations, the medians of the latest 30% of the best and of the median values are no "
             "better than those of the first 30%";
    }
  }
  const int n = static_cast<int>(m.size());
  const int axis = static_cast<int>(t_ % n);
  bool no_effect = true;
  const double step = 0.1 * sigma * run.axis_lengths[axis];
  for (int i = 0; i < n && no_effect; ++i) {
    const double b = run.axes == nullptr ? (i == axis ? 1.0 : 0.0) : (*run.axes)(i, axis);
    no_effect = m[i] + step * b == m[i];
  }
  if (no_effect) {
    return "noeffectaxis: m + 0.1 sigma D_i b_i equals m for the axis i = " + Str(axis);
  }
  for (int i = 0; i < n; ++i) {
    if (m[i] + 0.2 * sigma * std::sqrt(run.variances[i]) == m[i]) {
      return "noeffectcoord: m_i + 0.2 sigma sqrt(C_ii) equals m_i for i = " + Str(i);
    }
  }
  return {};
}

void RestartStopRules::Save(nlohmann::json* state) const {
  std::vector<int> equal(equal_.begin(), equal_.end());
  *state = {{"iterations", t_},
            {"best", std::vector<double>(best_.begin(), best_.end())},
            {"median", std::vector<double>(median_.begin(), median_.end())},
            {"equal", equal}};
}

void RestartStopRules::Load(const nlohmann::json& state, std::int64_t iterations) {
  const std::string who = "RestartStopRules";
  const std::int64_t t = JsonCounter(state.at("iterations"));
  if (t != iterations) {
    throw std::invalid_argument(who + ": saved iterations = " + Str(t) + ", the run has done " +
                                Str(iterations));
  }
  const auto keep = static_cast<std::size_t>(std::min(t, stagnation_window(t)));
  const auto keep_equal = static_cast<std::size_t>(std::min<std::int64_t>(t, n_));
  const nlohmann::json& best = state.at("best");
  const nlohmann::json& median = state.at("median");
  const nlohmann::json& equal = state.at("equal");
  if (!best.is_array() || !median.is_array() || !equal.is_array() || best.size() != keep ||
      median.size() != keep || equal.size() != keep_equal) {
    throw std::invalid_argument(
        who + ": saved histories of " + Str(static_cast<std::int64_t>(best.size())) + ", " +
        Str(static_cast<std::int64_t>(median.size())) + " and " +
        Str(static_cast<std::int64_t>(equal.size())) + " entries, expected " +
        Str(static_cast<std::int64_t>(keep)) + ", " + Str(static_cast<std::int64_t>(keep)) + " and " +
        Str(static_cast<std::int64_t>(keep_equal)) + " after " + Str(t) + " iterations");
  }
  std::deque<double> b, md;
  std::deque<bool> e;
  for (std::size_t i = 0; i < keep; ++i) {
    const double bi = HistoryValue(best[i]);
    const double mi = HistoryValue(median[i]);
    // A recorded value is finite or +inf, and the best is never worse than the median.
    if (std::isnan(bi) || std::isnan(mi) || bi == -kInf || mi == -kInf || bi > mi) {
      throw std::invalid_argument(who + ": saved best[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(bi) + " and median[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(mi) +
                                  " (each must be a number or +inf, the best no larger than the median)");
    }
    b.push_back(bi);
    md.push_back(mi);
  }
  for (std::size_t i = 0; i < keep_equal; ++i) {
    const int flag = JsonInteger<int>(equal[i]);
    if (flag != 0 && flag != 1) {
      throw std::invalid_argument(who + ": saved equal[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(flag) + " must be 0 or 1");
    }
    e.push_back(flag == 1);
  }
  t_ = t;
  best_ = std::move(b);
  median_ = std::move(md);
  equal_ = std::move(e);
}

}  // namespace sges
