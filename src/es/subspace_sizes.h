// The check of a subspace sampler's k and warm-up against the dimension, shared by Guided ES and SGES.
#pragma once

#include <string>

#include "core/validation.h"
#include "sges/core/format.h"

namespace sges::internal {

/// Returns true if subspace_dim < n and warmup >= subspace_dim; else false, refusing through fail.
template <class Fail>
bool SubspaceSizesValid(int subspace_dim, int warmup, int n, const Fail& fail) {
  if (subspace_dim >= n) {
    return fail("subspace_dim", Str(subspace_dim), "must be < the dimension n = " + Str(n));
  }
  if (warmup < subspace_dim) {
    return fail("warmup", Str(warmup), "must be >= subspace_dim = " + Str(subspace_dim));
  }
  return true;
}

}  // namespace sges::internal
