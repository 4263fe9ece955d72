#include "sges/es/direction_set.h"

#include <cmath>
#include <stdexcept>

#include "sges/core/format.h"

namespace sges {

std::string ToString(Origin origin) {
  switch (origin) {
    case Origin::kFull:
      return "full";
    case Origin::kSubspace:
      return "subspace";
    case Origin::kComplement:
      return "complement";
  }
  return InvalidEnumName("Origin", static_cast<int>(origin));
}

bool DirectionSet::IsValid(int count, std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  const auto entries = [](const auto& field) { return Str(static_cast<std::int64_t>(field.size())); };
  if (static_cast<std::int64_t>(raw.size()) != count)
    return fail("raw has " + entries(raw) + " entries for the " + Str(count) + " directions asked for");
  if (scale.size() != raw.size())
    return fail("scale has " + entries(scale) + " entries for " + Str(count) + " directions");
  if (origin.size() != raw.size())
    return fail("origin has " + entries(origin) + " entries for " + Str(count) + " directions");
  for (int i = 0; i < count; ++i) {
    if (raw[i] == nullptr) return fail("raw[" + Str(i) + "] is null");
    if (!std::isfinite(scale[i])) return fail("scale[" + Str(i) + "] = " + Str(scale[i]) + " must be finite");
    if (origin[i] != Origin::kFull && origin[i] != Origin::kSubspace && origin[i] != Origin::kComplement) {
      return fail("origin[" + Str(i) + "] = " + Str(static_cast<int>(origin[i])) +
                  " is not an Origin (full, subspace or complement)");
    }
  }
  return true;
}

std::string ToString(Normalization normalization) {
  switch (normalization) {
    case Normalization::kGaussian:
      return "gaussian";
    case Normalization::kExactNorm:
      return "exact-norm";
  }
  return InvalidEnumName("Normalization", static_cast<int>(normalization));
}

Normalization NormalizationFromString(const std::string& text) {
  if (text == "gaussian") return Normalization::kGaussian;
  if (text == "exact-norm") return Normalization::kExactNorm;
  throw std::invalid_argument("normalization: unknown value '" + text +
                              "' (expected gaussian or exact-norm)");
}

}  // namespace sges
