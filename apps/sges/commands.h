// The subcommands of the sges command line; each registers itself on the top-level app.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "sges/core/format.h"

namespace sges::cli {

/// A problem with the command line's input (flags, config, files): exit status 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Returns flag's value as a count, or throws UsageError unless it is a whole number from min to 9e18 (the
/// largest count an int64 holds with room to spare; a cast of a larger double, or of inf, is undefined).
inline std::int64_t WholeNumberFlag(const std::string& flag, double value, std::int64_t min) {
  if (!(value >= static_cast<double>(min)) || value != std::floor(value) || value > 9e18) {
    throw UsageError(flag + ": " + Str(value) + " must be a whole number from " + std::to_string(min) +
                     " to 9e18");
  }
  return static_cast<std::int64_t>(value);
}

/// Returns a --budget flag as a number of evaluations, or throws UsageError unless it is a whole number
/// from 1 to 9e18.
inline std::int64_t BudgetFlag(double budget) { return WholeNumberFlag("--budget", budget, 1); }

/// Checks a seed flag's text and rewrites it in plain decimal (pass it to Option::transform: check would
/// discard the rewrite). A seed is a whole number from 0 to 2^64 - 1 in decimal; CLI11 alone would read "-1"
/// as 2^64 - 1, clamp a larger number to 2^64 - 1, read "010" as octal 8 and take "" for no seed, all
/// without a word.
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto first = text.find_first_not_of(" \t");
        const auto last = text.find_last_not_of(" \t");
        const std::string digits = first == std::string::npos ? "" : text.substr(first, last + 1 - first);
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
            error != std::errc() || end != digits.data() + digits.size()) {
          return "'" + text + "' must be a whole number from 0 to 18446744073709551615";
        }
        text = std::to_string(value);
        return "";
      },
      "SEED >= 0");
}

/// What a subcommand does once its flags are parsed; returns the exit status.
using CommandAction = std::function<int()>;

/// Adds `sges run` to app; *action is set to run it when selected.
void AddRunCommand(CLI::App* app, CommandAction* action);
/// Adds `sges train` and `sges eval` to app.
void AddTrainCommand(CLI::App* app, CommandAction* action);
/// Prints the reinforcement-learning environments with their sizes (or why there are none).
void PrintEnvironments(std::ostream& out);
/// Adds `sges list` to app.
void AddListCommand(CLI::App* app, CommandAction* action);
/// Adds `sges compare` (the black-box study: grid, learning-rate choice, tables, figures, report) to app.
void AddCompareCommand(CLI::App* app, CommandAction* action);

}  // namespace sges::cli
