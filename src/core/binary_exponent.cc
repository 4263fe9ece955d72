#include "sges/core/binary_exponent.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace sges {

int LargestEntryExponent(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() == 0 || !v.allFinite()) return 0;
  const double top = v.cwiseAbs().maxCoeff();
  if (top == 0.0) return kZeroVectorExponent;
  int e = 0;
  std::frexp(top, &e);
  return e;
}

bool IsSavedBinaryExponent(const nlohmann::json& value) {
  // Compared as a double: get<int>() of a large value would not be defined.
  return value.is_number_integer() && value.get<double>() >= kMinBinaryExponent &&
         value.get<double>() <= kMaxBinaryExponent;
}

}  // namespace sges
