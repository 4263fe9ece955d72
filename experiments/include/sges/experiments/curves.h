// Curves over several runs: each run's history resampled onto a common evaluation grid, then the median and
// the min-max band over the runs at every grid point.
#pragma once

#include <functional>
#include <vector>

#include "sges/driver.h"

namespace sges::experiments {

/// The spread of one quantity over runs at one x.
struct BandPoint {
  double x = 0.0;       ///< Evaluations.
  double median = 0.0;  ///< Median over the runs that have a value here.
  double min = 0.0;     ///< Smallest value.
  double max = 0.0;     ///< Largest value.
  int count = 0;        ///< Runs that have a value here.
};

/// How a run's rows become one value per grid point.
enum class Resample {
  kLast,        ///< The last finite value at or before the point (a run's end value carries on).
  kWindowMean,  ///< The mean of the finite values since the previous grid point (none there: no value).
};

/// Picks the quantity of a history row (NaN where it is not measured).
using FieldOf = std::function<double(const IterationRecord&)>;

/// Returns the median band of field over runs at the grid points (x = evaluations); points where no run
/// has a value are left out.
std::vector<BandPoint> MedianBand(const std::vector<const std::vector<IterationRecord>*>& runs,
                                  const FieldOf& field, const std::vector<double>& grid, Resample how);

/// Returns points equally spaced values from lo to hi (both included; points >= 2).
std::vector<double> LinearGrid(double lo, double hi, int points);

/// Returns the evaluation counts of the rows of history where field is finite.
std::vector<double> MeasuredPoints(const std::vector<IterationRecord>& history, const FieldOf& field);

}  // namespace sges::experiments
