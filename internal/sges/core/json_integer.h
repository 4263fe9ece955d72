// Reading an integer from a saved document: exactly, or not at all.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>

namespace sges {

/// Returns j as an Int if it is an integer in Int's range (an integral float such as 3.0 included);
/// otherwise throws nlohmann::json::type_error, as j.get<Int>() does for a string or null.
///
/// j.get<Int>() alone converts 2.5 to 2, wraps 2^32 + 5 to 5 in an int, and converts NaN or 1e300 with
/// undefined behaviour; the states and files sges reads are written with integers, so those are someone's
/// edits, and refused.
template <std::integral Int>
Int JsonInteger(const nlohmann::json& j) {
  constexpr auto kLo = std::numeric_limits<Int>::min();
  constexpr auto kHi = std::numeric_limits<Int>::max();
  const auto refuse = [&j, kLo, kHi]() -> Int {
    throw nlohmann::json::type_error::create(302,
                                             "type must be an integer in [" + std::to_string(kLo) + ", " +
                                                 std::to_string(kHi) + "], but is " + j.dump(),
                                             nullptr);
  };
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    return std::cmp_less_equal(v, kHi) ? static_cast<Int>(v) : refuse();
  }
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    return std::in_range<Int>(v) ? static_cast<Int>(v) : refuse();
  }
  if (j.is_number_float()) {
    const double v = j.get<double>();
    // Int's range is [-2^digits, 2^digits) (signed) or [0, 2^digits) (unsigned): powers of two, exact.
    const double past = std::ldexp(1.0, std::numeric_limits<Int>::digits);
    const double lo = std::is_signed_v<Int> ? -past : 0.0;
    if (!(v == std::trunc(v) && v >= lo && v < past)) return refuse();
    return static_cast<Int>(v);
  }
  return refuse();  // a string, null, boolean, array or object
}

/// The largest count (of iterations, evaluations, pushes, timesteps, ...) JsonCounter accepts: 2^53, which no
/// run reaches (285 years at a million a second), so that a run can go on counting without overflow.
inline constexpr std::int64_t kMaxSavedCount = std::int64_t{1} << 53;

/// Returns JsonInteger<std::int64_t>(j) if it is at most kMaxSavedCount; otherwise throws
/// nlohmann::json::type_error. A negative value is returned, for the caller's message naming its field.
inline std::int64_t JsonCounter(const nlohmann::json& j) {
  const auto v = JsonInteger<std::int64_t>(j);
  if (v > kMaxSavedCount) {
    throw nlohmann::json::type_error::create(
        302,
        "type must be a count of at most 2^53 = " + std::to_string(kMaxSavedCount) + ", but is " + j.dump(),
        nullptr);
  }
  return v;
}

}  // namespace sges
