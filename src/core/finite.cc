#include "sges/core/finite.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sges/core/format.h"

namespace sges {

void RequireFinite(std::string_view what, std::span<const double> entries, std::string_view why) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!std::isfinite(entries[i])) {
      throw std::invalid_argument(std::string(what) + "[" + Str(static_cast<std::int64_t>(i)) +
                                  "] = " + Str(entries[i]) + " must be finite" + std::string(why));
    }
  }
}

}  // namespace sges
