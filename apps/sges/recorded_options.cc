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

}  // namespace sges::cli
