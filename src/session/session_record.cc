#include "sges/session/session_record.h"

#include "sges/config.h"
#include "sges/core/atomic_file.h"

namespace sges {

nlohmann::json SessionRecord(const std::string& command, const nlohmann::json& options,
                             const nlohmann::json& extra) {
  nlohmann::json record = {{"command", command}, {"version", SGES_VERSION}, {"options", options}};
  if (extra.is_object()) record.update(extra);
  return record;
}

void WriteSessionRecord(const std::string& path, const nlohmann::json& record) {
  WriteFileAtomically(path, record.dump(2) + "\n");
}

}  // namespace sges
