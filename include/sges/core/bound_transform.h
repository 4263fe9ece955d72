// The boundary transformation that pycma documents as BoundTransform (BoxConstraintsLinQuadTransformation):
// a map of the real line onto [lower, upper] that is the identity inside, quadratic near each bound and
// periodic (mirrored) outside, so that a strategy can search the unbounded genotype while every phenotype it
// hands to the objective lies in the box.
//
// With w = upper - lower, the widths of the quadratic pieces are a_l = min(w / 2, (1 + |lower|) / 20) and
// a_u = min(w / 2, (1 + |upper|) / 20). On [lower - a_l, upper + a_u] the map is
//   lower + (x - (lower - a_l))^2 / (4 a_l)   for x < lower + a_l,
//   x                                          for lower + a_l <= x <= upper - a_u,
//   upper - (x - (upper + a_u))^2 / (4 a_u)   for x > upper - a_u,
// continuous with a continuous first derivative (1 at the joins, 0 at the bounds), and a point outside that
// interval is first mirrored into it with period 2 (w + a_l + a_u). A bound that is infinite is no bound:
// that side is the identity (and a one-sided box mirrors at lower - a_l or upper + a_u without a period).
#pragma once

namespace sges {

/// Returns the phenotype of genotype x in [lower, upper] (lower < upper, either side possibly infinite):
/// always in [lower, upper]; x itself where lower + a_l <= x <= upper - a_u; an infinite x goes to the bound
/// on its side, a NaN stays NaN.
double TransformIntoBounds(double x, double lower, double upper);

/// Returns a genotype whose phenotype is y, for y in [lower, upper]: y itself in the linear part, the
/// preimage in [lower - a_l, lower + a_l) or (upper - a_u, upper + a_u] near a bound. A y outside the box
/// is taken as its projection onto it.
double GenotypeInBounds(double y, double lower, double upper);

}  // namespace sges
