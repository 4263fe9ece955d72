// An objective whose thread_safety() is no ThreadSafety, for the tests that evaluators refuse it.
#pragma once

#include <string>

#include "sges/objective.h"

namespace sges::testing {

/// f(x) = sum_i x_i in dimension n, named "confused", whose thread_safety() is 3: no ThreadSafety.
class ConfusedObjective final : public Objective {
 public:
  /// An objective of dimension n.
  explicit ConfusedObjective(int n) : n_(n) {}
  int dimension() const override { return n_; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    return x.sum();
  }
  ThreadSafety thread_safety() const override { return static_cast<ThreadSafety>(3); }
  std::string name() const override { return "confused"; }

 private:
  int n_;
};

}  // namespace sges::testing
