#include "sges/core/box.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "sges/core/bound_transform.h"
#include "sges/core/bounds_options.h"

namespace sges {
namespace {

// The n bounds of one side: `none` for an empty side, the one value for every coordinate, or the n values.
Eigen::VectorXd Side(const Eigen::VectorXd& given, int n, double none, const char* name) {
  if (given.size() == 0) return Eigen::VectorXd::Constant(n, none);
  if (given.size() == 1) return Eigen::VectorXd::Constant(n, given[0]);
  if (given.size() == n) return given;
  throw std::invalid_argument(std::string("Box: ") + name + " has " + std::to_string(given.size()) +
                              " entries for dimension " + std::to_string(n) + " (expected 1 or n)");
}

}  // namespace

Box::Box(const BoundsOptions& options, int n, BoxRepair repair)
    : lower_(Side(options.lower, n, -std::numeric_limits<double>::infinity(), "lower")),
      upper_(Side(options.upper, n, std::numeric_limits<double>::infinity(), "upper")),
      repair_(repair),
      bounded_(options.bounded()) {}

void Box::Repair(Eigen::Ref<Eigen::VectorXd> x) const {
  if (!bounded_) return;
  if (repair_ == BoxRepair::kProjection) {
    Project(x);
    return;
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = TransformIntoBounds(x[i], lower_[i], upper_[i]);
}

void Box::Project(Eigen::Ref<Eigen::VectorXd> x) const {
  // std::clamp keeps a NaN (every comparison with it is false).
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lower_[i], upper_[i]);
}

void Box::Genotype(Eigen::Ref<Eigen::VectorXd> x) const {
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = GenotypeInBounds(x[i], lower_[i], upper_[i]);
}

int Box::FirstOutside(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (x[i] < lower_[i] || x[i] > upper_[i]) return static_cast<int>(i);
  }
  return -1;
}

int Box::CountOutside(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  int count = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) count += x[i] < lower_[i] || x[i] > upper_[i];
  return count;
}

}  // namespace sges
