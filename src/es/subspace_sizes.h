// The check of a subspace sampler's k and warm-up against the dimension, shared by Guided ES and SGES.
#pragma once

#include <string>

#include "core/validation.h"
#include "sges/core/format.h"

namespace sges::internal {

/// Returns true if 1 <= subspace_dim < n and warmup >= subspace_dim; else false, naming the field in *why.
inline bool SubspaceSizesValid(int subspace_dim, int warmup, int n, std::string* why) {
  const auto fail = Refuser(why);
  if (subspace_dim < 1) return fail("subspace_dim (k) = " + Str(subspace_dim) + " must be >= 1");
  if (subspace_dim >= n) {
    return fail("subspace_dim (k) = " + Str(subspace_dim) + " must be < the dimension n = " + Str(n));
  }
  if (warmup < subspace_dim) {
    return fail("warmup (Tw) = " + Str(warmup) + " must be >= subspace_dim (k) = " + Str(subspace_dim));
  }
  return true;
}

}  // namespace sges::internal
