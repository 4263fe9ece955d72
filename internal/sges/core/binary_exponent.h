// Binary exponents for keeping vectors of extreme norm scaled by a power of two (exact, so bit-identical).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json_fwd.hpp>

namespace sges {

/// What LargestEntryExponent returns for a vector of zeros.
inline constexpr int kZeroVectorExponent = std::numeric_limits<int>::min();
/// Smallest binary exponent a scale can take (that of the smallest subnormal double).
inline constexpr int kMinBinaryExponent = -1074;
/// Largest binary exponent a scale can take (that of DBL_MAX's next power of two).
inline constexpr int kMaxBinaryExponent = 1024;

/// Returns e with the largest |entry| of v in [2^(e-1), 2^e); kZeroVectorExponent if v is all zeros, and 0
/// if it is empty or has non-finite entries (no power of two makes those finite).
int LargestEntryExponent(const Eigen::Ref<const Eigen::VectorXd>& v);

/// Returns true if a saved scale exponent is an integer in [kMinBinaryExponent, kMaxBinaryExponent].
bool IsSavedBinaryExponent(const nlohmann::json& value);

}  // namespace sges
