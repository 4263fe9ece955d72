#include "sges/session/recorded_options.h"

#include <algorithm>

namespace sges {

bool SameRun(const nlohmann::json& recorded, const nlohmann::json& now) {
  for (const auto& [key, value] : now.items()) {
    if (recorded.contains(key) && recorded.at(key) != value) return false;
  }
  return true;
}

std::vector<std::string> DifferingKeys(const nlohmann::json& recorded, const nlohmann::json& now,
                                       const std::vector<std::string>& ignored) {
  auto kept = [&](const std::string& key) {
    return std::find(ignored.begin(), ignored.end(), key) == ignored.end();
  };
  std::vector<std::string> keys;
  for (const auto& [key, value] : now.items()) {
    if (kept(key) && (!recorded.contains(key) || recorded.at(key) != value)) keys.push_back(key);
  }
  for (const auto& [key, value] : recorded.items()) {
    if (kept(key) && !now.contains(key)) keys.push_back(key);
  }
  return keys;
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
