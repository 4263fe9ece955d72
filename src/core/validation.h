// How the library's options are checked: an IsValid runs its description's field checks, then refuses what
// depends on several fields (or on n) through Refuser; a constructor takes its options through Validated,
// which throws OptionError before any member is built from them.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "sges/core/option_error.h"
#include "sges/core/options_description.h"

namespace sges::internal {

/// Returns fail, which stores a refusal in *why (when why is not null) and returns false: fail(refusal),
/// or fail(field, value, reason) with field a name of description's fields, whose key it adds.
template <class T>
auto Refuser(Refusal* why, const OptionsDescription<T>& description) {
  struct Fail {
    Refusal* why;
    const OptionsDescription<T>* description;
    bool operator()(Refusal refusal) const {
      if (why) *why = std::move(refusal);
      return false;
    }
    bool operator()(const std::string& field, std::string value, std::string reason) const {
      std::string key;
      for (const auto& e : description->entries()) {
        if (e.field.name == field) key = e.field.key;
      }
      return (*this)(Refusal{field, key, std::move(value), std::move(reason)});
    }
  };
  return Fail{why, &description};
}

/// Returns fail(message), which sets *why to message (when why is not null) and returns false: the refusal
/// of the checks that have no description (a DirectionSet, RunOptions).
inline auto Refuser(std::string* why) {
  return [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
}

/// Returns options if options.IsValid(args..., &why); else throws OptionError(type, why) for options with a
/// description, std::invalid_argument("<type>: <why>") for the others.
template <class Options, class... Args>
const Options& Validated(const char* type, const Options& options, const Args&... args) {
  if constexpr (requires(Refusal * r) { options.IsValid(args..., r); }) {
    Refusal why;
    if (!options.IsValid(args..., &why)) throw OptionError(type, std::move(why));
  } else {
    std::string why;
    if (!options.IsValid(args..., &why)) throw std::invalid_argument(std::string(type) + ": " + why);
  }
  return options;
}

}  // namespace sges::internal
