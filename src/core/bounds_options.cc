#include "sges/core/bounds_options.h"

#include <utility>

#include "core/validation.h"
#include "sges/core/box.h"
#include "sges/core/format.h"

namespace sges {
namespace {

// "lower" for a bound of every coordinate, "lower[i]" for one of coordinate i.
std::string Named(const char* side, const Eigen::VectorXd& given, int i) {
  return given.size() == 1 ? std::string(side) : std::string(side) + "[" + Str(i) + "]";
}

}  // namespace

const OptionsDescription<BoundsOptions>& BoundsOptions::Description() {
  using O = BoundsOptions;
  static const auto d =
      OptionsDescription<O>("BoundsOptions")
          .AddNumbers(
              &O::lower, "lower", "lower",
              "Lower bound of every coordinate, or a comma list of one per coordinate (none if empty)")
          .AddNumbers(
              &O::upper, "upper", "upper",
              "Upper bound of every coordinate, or a comma list of one per coordinate (none if empty)");
  return d;
}

bool BoundsOptions::IsValid(int n, Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  for (const auto* side : {&lower, &upper}) {
    const auto size = side->size();
    if (size > 1 && size != n) {
      const OptionField& f = *Description().Find(side == &lower ? "lower" : "upper");
      return fail(f.name, ToText(Description().Get(*this, f.key)),
                  "must have 1 entry or n = " + Str(n) + ", not " + Str(static_cast<int>(size)));
    }
  }
  if (lower.size() == 0 || upper.size() == 0) return true;
  for (int i = 0; i < n; ++i) {
    const double lo = lower[lower.size() == 1 ? 0 : i], hi = upper[upper.size() == 1 ? 0 : i];
    if (!(lo < hi)) {
      const bool scalar = lower.size() == 1 && upper.size() == 1;
      return fail("lower", Str(lo),
                  "must be < " + Named("upper", upper, i) + " = " + Str(hi) +
                      (scalar ? std::string() : " (coordinate " + Str(i) + ")"));
    }
    if (lower.size() == 1 && upper.size() == 1) break;
  }
  return true;
}

BoundsOptions BoundsOptions::Uniform(double lower, double upper) {
  BoundsOptions b;
  b.lower = Eigen::VectorXd::Constant(1, lower);
  b.upper = Eigen::VectorXd::Constant(1, upper);
  return b;
}

BoundsOptions BoundsOptions::PerCoordinate(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  BoundsOptions b;
  b.lower = std::move(lower);
  b.upper = std::move(upper);
  return b;
}

std::string StartOutsideNote(const BoundsOptions& bounds, const Eigen::VectorXd& x0) {
  const int n = static_cast<int>(x0.size());
  const Box box(bounds, n, BoxRepair::kProjection);
  const int i = box.FirstOutside(x0);
  if (i < 0) return "";
  const bool below = x0[i] < box.lower()[i];
  const std::string bound = below ? Named("lower", bounds.lower, i) + " = " + Str(box.lower()[i])
                                  : Named("upper", bounds.upper, i) + " = " + Str(box.upper()[i]);
  return "x0[" + Str(i) + "] = " + Str(x0[i]) + " is " + (below ? "below " : "above ") + bound + " (" +
         Str(box.CountOutside(x0)) + " of " + Str(n) +
         " coordinates outside): the strategy starts from its projection onto the box";
}

}  // namespace sges
