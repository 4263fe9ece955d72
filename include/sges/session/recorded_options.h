// Matching a run's recorded options (config.json, a checkpoint's) with those of the command resuming it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sges {

/// Returns true if a checkpoint recorded with options recorded belongs to the run now describes: every option
/// of now that recorded has is equal. A key recorded lacks was added since (its config.json lacked it too, so
/// --resume gave it its default); a key now lacks is not an option of the algorithm, and cannot change it.
bool SameRun(const nlohmann::json& recorded, const nlohmann::json& now);
/// Returns the keys, ignored aside, that recorded and now give different values or that one of them lacks:
/// now's keys first, then those only recorded has. Stricter than SameRun, for records whose keys are all
/// options (compare.json: an option it lacks is one that a resume set, not one added since).
std::vector<std::string> DifferingKeys(const nlohmann::json& recorded, const nlohmann::json& now,
                                       const std::vector<std::string>& ignored = {});
/// Returns options without the given keys.
nlohmann::json WithoutKeys(nlohmann::json options, const std::vector<std::string>& keys);
/// Returns true if a and b have equal values (or both lack) every one of keys.
bool SameValues(const nlohmann::json& a, const nlohmann::json& b, const std::vector<std::string>& keys);

}  // namespace sges
