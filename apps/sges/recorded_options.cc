#include "recorded_options.h"

#include <cmath>

#include "commands.h"
#include "sges/core/format.h"

namespace sges::cli {

void RequireFiniteNumbers(const nlohmann::json& options) {
  for (const auto& [name, value] : options.items()) {
    if (value.is_number_float() && !std::isfinite(value.get<double>())) {
      throw UsageError("--" + name + ": " + Str(value.get<double>()) + " must be a finite number");
    }
  }
}

bool SameRun(const nlohmann::json& recorded, const nlohmann::json& now) {
  for (const auto& [key, value] : now.items()) {
    if (recorded.contains(key) && recorded.at(key) != value) return false;
  }
  return true;
}

}  // namespace sges::cli
