#include "sges/session/recorded_options.h"

namespace sges {

bool SameRun(const nlohmann::json& recorded, const nlohmann::json& now) {
  for (const auto& [key, value] : now.items()) {
    if (recorded.contains(key) && recorded.at(key) != value) return false;
  }
  return true;
}

nlohmann::json WithoutKeys(nlohmann::json options, const std::vector<std::string>& keys) {
  for (const std::string& key : keys) options.erase(key);
  return options;
}

bool SameValues(const nlohmann::json& a, const nlohmann::json& b, const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    if (a.contains(key) != b.contains(key) || (a.contains(key) && a.at(key) != b.at(key))) return false;
  }
  return true;
}

}  // namespace sges
