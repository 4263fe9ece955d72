#include "sges/core/bound_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sges {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The width of the quadratic piece at a finite bound b of a box of width w: min(w / 2, (1 + |b|) / 20).
double QuadraticWidth(double bound, double width) {
  return std::min(width / 2.0, (1.0 + std::abs(bound)) / 20.0);
}

}  // namespace

double TransformIntoBounds(double x, double lower, double upper) {
  const bool has_lower = lower > -kInf, has_upper = upper < kInf;
  if (std::isnan(x) || (!has_lower && !has_upper)) return x;
  if (std::isinf(x)) {
    if (x < 0) return has_lower ? lower : x;
    return has_upper ? upper : x;
  }
  const double width = upper - lower;
  const double al = has_lower ? QuadraticWidth(lower, width) : 0.0;
  const double au = has_upper ? QuadraticWidth(upper, width) : 0.0;
  // The linear part: x itself, with no arithmetic that could round it.
  if ((!has_lower || x >= lower + al) && (!has_upper || x <= upper - au)) return x;
  // Mirrored into [lower - al, upper + au] (only from outside it, so that the pieces near the bounds see x
  // as it is).
  const double lo = lower - al, hi = upper + au;
  double t = x;
  if (has_lower && has_upper) {
    if (t < lo || t > hi) {
      const double span = hi - lo;
      double r = std::fmod(t - lo, 2.0 * span);  // exact
      if (r < 0.0) r += 2.0 * span;
      if (r > span) r = 2.0 * span - r;
      t = lo + r;
    }
  } else if (has_lower) {
    if (t < lo) t = 2.0 * lo - t;
  } else if (t > hi) {
    t = 2.0 * hi - t;
  }
  double y = t;
  if (has_lower && t < lower + al) {
    y = lower + (t - lo) * (t - lo) / (4.0 * al);
  } else if (has_upper && t > upper - au) {
    y = upper - (t - hi) * (t - hi) / (4.0 * au);
  }
  // In [lower, upper] by construction; the clamp only absorbs the rounding of the pieces.
  return std::clamp(y, lower, upper);
}

double GenotypeInBounds(double y, double lower, double upper) {
  const bool has_lower = lower > -kInf, has_upper = upper < kInf;
  if (std::isnan(y)) return y;
  y = std::clamp(y, lower, upper);
  const double width = upper - lower;
  if (has_lower) {
    const double al = QuadraticWidth(lower, width);
    if (y < lower + al) return lower - al + 2.0 * std::sqrt(al * (y - lower));
  }
  if (has_upper) {
    const double au = QuadraticWidth(upper, width);
    if (y > upper - au) return upper + au - 2.0 * std::sqrt(au * (upper - y));
  }
  return y;
}

}  // namespace sges
