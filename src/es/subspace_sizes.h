// A subspace sampler's k and warm-up: their fields and their check against the dimension, shared by Guided
// ES, SGES and ASEBO.
#pragma once

#include <string>
#include <utility>

#include "core/validation.h"
#include "sges/core/format.h"
#include "sges/core/options_description.h"

namespace sges::internal {

/// The docs of k and warmup for the samplers whose subspace the last k estimates span.
inline constexpr const char* kSubspaceDoc = "Subspace dimension k: the last k estimates span it";
/// The doc of their warm-up.
inline constexpr const char* kWarmupDoc = "Warm-up iterations Tw >= k of plain ES";

/// Returns the description of type T whose first fields are k (T::subspace_dim) and warmup (T::warmup).
template <class T>
OptionsDescription<T> SubspaceDescription(std::string type, std::string k_doc, std::string warmup_doc) {
  OptionsDescription<T> d(std::move(type));
  d.Add(&T::subspace_dim, "subspace_dim", "k", std::move(k_doc), NumberRange::AtLeast(1))
      .Add(&T::warmup, "warmup", "warmup", std::move(warmup_doc), NumberRange::AtLeast(1));
  return d;
}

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
