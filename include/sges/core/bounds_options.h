// Box bounds as options: lower and upper, each empty (no bound), one number for every coordinate, or one
// number per coordinate. Every strategy's options nest them under the keys "lower" and "upper".
#pragma once

#include <Eigen/Core>
#include <string>

#include "sges/core/options_description.h"

namespace sges {

/// Bounds lower <= x <= upper on the points a strategy hands to the objective (empty sides: unbounded).
///
/// Each side holds no entry (no bound on that side), one entry (the bound of every coordinate) or n entries
/// (one per coordinate); every entry is finite, and lower_i < upper_i wherever both sides have a bound.
struct BoundsOptions {
  Eigen::VectorXd lower;  ///< Lower bounds: none, one for every coordinate, or one per coordinate.
  Eigen::VectorXd upper;  ///< Upper bounds: none, one for every coordinate, or one per coordinate.

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<BoundsOptions>& Description();
  /// Returns true if usable for dimension n; otherwise writes the offending field and its value to why.
  bool IsValid(int n, Refusal* why = nullptr) const;
  /// Returns true if either side has a bound.
  bool bounded() const { return lower.size() > 0 || upper.size() > 0; }
  /// Returns lower <= x_i <= upper for every coordinate.
  static BoundsOptions Uniform(double lower, double upper);
  /// Returns lower_i <= x_i <= upper_i, one bound per coordinate on each side.
  static BoundsOptions PerCoordinate(Eigen::VectorXd lower, Eigen::VectorXd upper);
};

/// Returns "" if x0 lies in the box of bounds, else a sentence saying how many of its coordinates do not and
/// the first of them ("x0[3] = 7 is above upper[3] = 5 (1 of 10 coordinates outside): the strategy starts
/// from its projection onto the box"); bounds must be valid for x0's size. The strategies start from the
/// projection without a word: the command line and the Python package show this sentence, as pycma warns.
std::string StartOutsideNote(const BoundsOptions& bounds, const Eigen::VectorXd& x0);

}  // namespace sges
