// How the library's options are checked: an IsValid refuses through Refuser, and a constructor takes its
// options through Validated, which throws "<Type>: <why>" before any member is built from them.
#pragma once

#include <stdexcept>
#include <string>

namespace sges::internal {

/// Returns fail(message), which sets *why to message (when why is not null) and returns false.
inline auto Refuser(std::string* why) {
  return [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
}

/// Returns options if options.IsValid(args..., &why); else throws std::invalid_argument("<type>: <why>").
template <class Options, class... Args>
const Options& Validated(const char* type, const Options& options, const Args&... args) {
  std::string why;
  if (!options.IsValid(args..., &why)) throw std::invalid_argument(std::string(type) + ": " + why);
  return options;
}

}  // namespace sges::internal
