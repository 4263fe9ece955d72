// How a sampler that computes its directions into a DirectionSet's buffer hands them out.
#pragma once

#include <cmath>

#include "sges/es/direction_set.h"

namespace sges::internal {

/// Appends columns 0..m-1 of out->buffer to out as full-space directions, scaled to norm sqrt(n) for
/// exact-norm directions and by 1 for Gaussian ones.
inline void AppendBufferColumns(int m, int n, Normalization normalization, DirectionSet* out) {
  const bool exact = normalization == Normalization::kExactNorm;
  for (int i = 0; i < m; ++i) {
    out->raw.push_back(out->buffer.col(i).data());
    out->scale.push_back(exact ? std::sqrt(static_cast<double>(n)) / out->buffer.col(i).norm() : 1.0);
    out->origin.push_back(Origin::kFullSpace);
  }
}

}  // namespace sges::internal
