// The checks every LoadState makes first: the saved state is of this strategy, seed and dimension.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "sges/core/json_integer.h"

namespace sges::internal {

/// Throws std::invalid_argument "who: state is of strategy 'S', not 'name'" unless state["strategy"] is name.
inline void RequireSavedStrategy(const nlohmann::json& state, const std::string& who,
                                 const std::string& name) {
  const std::string strategy = state.at("strategy").get<std::string>();
  if (strategy != name) {
    throw std::invalid_argument(who + ": state is of strategy '" + strategy + "', not '" + name + "'");
  }
}

/// Throws std::invalid_argument "who: state has seed S, this run has T" unless state["seed"] is seed.
inline void RequireSavedSeed(const nlohmann::json& state, const std::string& who, std::uint64_t seed) {
  const auto saved = JsonInteger<std::uint64_t>(state.at("seed"));
  if (saved != seed) {
    throw std::invalid_argument(who + ": state has seed " + std::to_string(saved) + ", this run has " +
                                std::to_string(seed));
  }
}

/// Throws std::invalid_argument "who: state has dimension N, expected n" unless state["dimension"] is n;
/// returns n.
inline int RequireSavedDimension(const nlohmann::json& state, const std::string& who, int n) {
  const int saved = JsonInteger<int>(state.at("dimension"));
  if (saved != n) {
    throw std::invalid_argument(who + ": state has dimension " + std::to_string(saved) + ", expected " +
                                std::to_string(n));
  }
  return n;
}

}  // namespace sges::internal
