#include "sges/es/fitness_shaping.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "sges/core/format.h"

namespace sges {

const std::vector<std::pair<FitnessShaping, const char*>>& FitnessShapingNames() {
  static const std::vector<std::pair<FitnessShaping, const char*>> names = {
      {FitnessShaping::kNone, "none"}, {FitnessShaping::kCenteredRanks, "centered-ranks"}};
  return names;
}

std::string ToString(FitnessShaping shaping) {
  for (const auto& [value, name] : FitnessShapingNames()) {
    if (value == shaping) return name;
  }
  return InvalidEnumName("FitnessShaping", static_cast<int>(shaping));
}

FitnessShaping FitnessShapingFromString(const std::string& text) {
  for (const auto& [value, name] : FitnessShapingNames()) {
    if (text == name) return value;
  }
  throw std::invalid_argument("fitness_shaping: unknown value '" + text +
                              "' (expected none or centered-ranks)");
}

void CenteredRanks(std::span<const double> values, std::span<double> out) {
  const std::size_t n = values.size();
  if (out.size() != n) throw std::invalid_argument("CenteredRanks: out has another size than values");
  if (n == 1) out[0] = 0.0;
  if (n <= 1) return;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  const double top = static_cast<double>(n - 1);
  for (std::size_t rank = 0; rank < n; ++rank) out[order[rank]] = static_cast<double>(rank) / top - 0.5;
}

}  // namespace sges
