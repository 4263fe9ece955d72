#include "sges/es/direction_set.h"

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
