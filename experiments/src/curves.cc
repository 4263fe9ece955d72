#include "sges/experiments/curves.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sges/experiments/compare_results.h"

namespace sges::experiments {
namespace {

std::vector<double> Resampled(const std::vector<IterationRecord>& rows, const FieldOf& field,
                              const std::vector<double>& grid, Resample how) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(grid.size(), nan);
  std::size_t i = 0;
  double last = nan;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    double sum = 0.0;
    int count = 0;
    while (i < rows.size() && static_cast<double>(rows[i].evaluations) <= grid[g]) {
      const double v = field(rows[i]);
      if (std::isfinite(v)) {
        last = v;
        sum += v;
        ++count;
      }
      ++i;
    }
    if (how == Resample::kLast) {
      out[g] = last;
    } else if (count > 0) {
      out[g] = sum / count;
    }
  }
  return out;
}

}  // namespace

std::vector<BandPoint> MedianBand(const std::vector<const std::vector<IterationRecord>*>& runs,
                                  const FieldOf& field, const std::vector<double>& grid, Resample how) {
  std::vector<std::vector<double>> per_run;
  for (const auto* rows : runs) per_run.push_back(Resampled(*rows, field, grid, how));
  std::vector<BandPoint> band;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    std::vector<double> values;
    for (const auto& r : per_run) {
      if (std::isfinite(r[g])) values.push_back(r[g]);
    }
    if (values.empty()) continue;
    BandPoint p;
    p.x = grid[g];
    p.median = Median(values);
    p.min = *std::min_element(values.begin(), values.end());
    p.max = *std::max_element(values.begin(), values.end());
    p.count = static_cast<int>(values.size());
    band.push_back(p);
  }
  return band;
}

std::vector<double> LinearGrid(double lo, double hi, int points) {
  std::vector<double> grid(std::max(points, 2));
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(grid.size() - 1);
  }
  return grid;
}

std::vector<double> MeasuredPoints(const std::vector<IterationRecord>& history, const FieldOf& field) {
  std::vector<double> points;
  for (const auto& row : history) {
    if (std::isfinite(field(row))) points.push_back(static_cast<double>(row.evaluations));
  }
  return points;
}

}  // namespace sges::experiments
