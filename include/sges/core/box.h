// A box lower <= x <= upper in R^n and the way a strategy brings points into it: projection (the gradient ES
// family) or pycma's boundary transformation (CMA-ES). CandidateBatch::Point applies it to every candidate.
#pragma once

#include <Eigen/Core>

namespace sges {

struct BoundsOptions;

/// How a Box brings a point into itself, coordinate by coordinate.
enum class BoxRepair {
  kProjection,      ///< Clip to [lower_i, upper_i]: the nearest point of the box.
  kTransformation,  ///< TransformIntoBounds: pycma's periodic quadratic-linear map onto [lower_i, upper_i].
};

/// The box of dimension n that validated BoundsOptions describe (-inf / +inf where a side has no bound).
class Box {
 public:
  /// An unbounded box of dimension 0 (bounded() is false).
  Box() = default;
  /// Builds the box of options for dimension n; options must be valid for n (BoundsOptions::IsValid).
  Box(const BoundsOptions& options, int n, BoxRepair repair);

  /// Returns true if some coordinate has a bound (false for options with neither side).
  bool bounded() const { return bounded_; }
  /// Returns how Repair brings points into the box.
  BoxRepair repair() const { return repair_; }
  /// Returns the lower bounds (n; -inf where none).
  const Eigen::VectorXd& lower() const { return lower_; }
  /// Returns the upper bounds (n; +inf where none).
  const Eigen::VectorXd& upper() const { return upper_; }

  /// Brings x into the box in place, by repair(): every finite or infinite entry ends in [lower_i, upper_i]
  /// (a NaN stays NaN). Does nothing if the box is unbounded.
  void Repair(Eigen::Ref<Eigen::VectorXd> x) const;
  /// Clips x to the box in place (the projection), whatever repair() is.
  void Project(Eigen::Ref<Eigen::VectorXd> x) const;
  /// Writes to x a genotype whose transformation is the projection of x onto the box (GenotypeInBounds per
  /// coordinate): where CMA-ES starts its mean so that its first phenotype is x0.
  void Genotype(Eigen::Ref<Eigen::VectorXd> x) const;
  /// Returns the first coordinate of x below its lower or above its upper bound, or -1 if none is.
  int FirstOutside(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Returns how many coordinates of x are outside the box.
  int CountOutside(const Eigen::Ref<const Eigen::VectorXd>& x) const;

 private:
  Eigen::VectorXd lower_, upper_;
  BoxRepair repair_ = BoxRepair::kProjection;
  bool bounded_ = false;
};

}  // namespace sges
