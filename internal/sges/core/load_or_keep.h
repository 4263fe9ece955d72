// Loading a saved state all or nothing: a state that does not fit leaves the object as it was.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace sges {

/// Runs load(state); if it throws, loads back what save wrote before and throws std::invalid_argument
/// naming who and the cause (a malformed document's json exception included).
template <typename Save, typename Load>
void LoadOrKeep(const nlohmann::json& state, const std::string& who, Save&& save, Load&& load) {
  nlohmann::json backup;
  save(&backup);
  std::string why;
  try {
    load(state);
    return;
  } catch (const std::invalid_argument& e) {
    why = e.what();
  } catch (const nlohmann::json::exception& e) {
    why = who + ": malformed state (" + e.what() + ")";
  }
  load(backup);
  throw std::invalid_argument(why);
}

}  // namespace sges
