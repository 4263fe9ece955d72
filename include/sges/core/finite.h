// The check every LoadState makes of a saved array that a run only ever fills with finite numbers.
#pragma once

#include <span>
#include <string_view>

namespace sges {

/// Throws std::invalid_argument "<what>[i] = <value> must be finite<why>" for the first non-finite entry.
void RequireFinite(std::string_view what, std::span<const double> entries, std::string_view why = {});

}  // namespace sges
