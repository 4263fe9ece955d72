// Research probes of a Loop: the cosine to the true gradient and the estimator's variance, each an
// Observer that fills its history column.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "sges/loop/observer.h"
#include "sges/strategy.h"

namespace sges {

/// Fills the cosine column: the angle between the strategy's estimate and the objective's true gradient at
/// the iterate the iteration started from (only for objectives that have a gradient).
class CosineMonitor : public Observer {
 public:
  std::optional<Stop> BeforeIteration(const Loop& loop) override;
  void Fill(const Loop& loop, IterationRecord* row) override;

 private:
  Eigen::VectorXd true_gradient_;
};

/// Fills the variance column every few iterations: the estimator's variance from repeated independent
/// estimates at the iterate, by the strategy's probe API (AskProbe, ProbeEstimate), outside the budget.
class VarianceProbe : public Observer {
 public:
  /// Probes strategy (not owned; the loop's) with repeats (>= 2) estimates every every (>= 1) iterations.
  VarianceProbe(Strategy* strategy, int repeats, int every)
      : strategy_(strategy), repeats_(repeats), every_(every) {}
  std::optional<Stop> BeforeIteration(const Loop& loop) override;
  void Fill(const Loop& loop, IterationRecord* row) override { row->variance = variance_; }

 private:
  Strategy* strategy_;
  int repeats_;
  int every_;
  double variance_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values_;
  std::vector<Eigen::VectorXd> estimates_;
};

/// Returns the cosine of the angle between a and b; NaN if either is zero or has a non-finite entry.
double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace sges
