// Small helpers that print numbers the same way in every error message.
#pragma once

#include <cstdint>
#include <string>

namespace sges {

/// Formats a double with up to 17 significant digits (round-trip exact), without trailing zeros.
std::string Str(double value);
/// Formats an integer.
inline std::string Str(int value) { return std::to_string(value); }
/// Formats a 64-bit integer.
inline std::string Str(std::int64_t value) { return std::to_string(value); }
/// Returns "invalid <type> (<value>)": what ToString names an enum value outside its enumerators, so that
/// no such value is ever written or shown as one of them.
inline std::string InvalidEnumName(const char* type, int value) {
  return std::string("invalid ") + type + " (" + std::to_string(value) + ")";
}

}  // namespace sges
