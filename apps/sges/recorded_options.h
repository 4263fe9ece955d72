// The options a run records in its config.json must read back from it: JSON has no inf or nan.
#pragma once

#include <nlohmann/json.hpp>

namespace sges::cli {

/// Throws UsageError naming the first option of options ({"flag-name": value, ...}) whose value is a number
/// that is not finite: nlohmann writes it as null, which neither --config nor --resume reads back. The
/// library checks the options an algorithm uses; this catches a non-finite value of one it does not use
/// ("--alpha-max inf" with --algo es), which the run would record and then could not resume.
void RequireFiniteNumbers(const nlohmann::json& options);

}  // namespace sges::cli
