// A session's record (config.json, compare.json): what ran, under which options, written atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace sges {

/// Returns {command, version, options} with the fields of extra (an object) added: the record of a session.
nlohmann::json SessionRecord(const std::string& command, const nlohmann::json& options,
                             const nlohmann::json& extra = nlohmann::json::object());
/// Writes record to path atomically (a reader sees the old record or the new one, never a torn one), as
/// JSON indented by two spaces with a final newline.
void WriteSessionRecord(const std::string& path, const nlohmann::json& record);

}  // namespace sges
