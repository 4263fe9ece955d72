#include "sges/session/output_directory.h"

#include <filesystem>
#include <utility>

#include "sges/core/atomic_file.h"
#include "sges/session/session_error.h"

namespace sges {

namespace fs = std::filesystem;

OutputDirectory::OutputDirectory(OutputDirectoryOptions options) : options_(std::move(options)) {}

void OutputDirectory::Open() {
  const OutputRank& ranks = options_.ranks;
  const std::string& dir = options_.directory;
  if (options_.resume) {
    bool busy = false;
    if (!dir.empty() && ranks.is_output() && fs::is_directory(dir)) busy = lock_.emplace(dir).busy();
    if (ranks.agree(busy)) throw SessionError(DirectoryInUse("--resume", dir));
    return;
  }
  const bool file = !dir.empty() && ranks.is_output() && fs::exists(dir) && !fs::is_directory(dir);
  if (ranks.agree(file)) throw SessionError("--out: '" + options_.out + "' exists and is not a directory");
  if (options_.force) return;
  bool holds = false;
  if (ranks.is_output()) {
    for (const std::string& marker : options_.markers) holds = holds || fs::exists(marker);
  }
  if (ranks.agree(holds)) {
    throw SessionError("--out: '" + options_.out + "' already holds " + options_.holds + " (" +
                       options_.force_hint + ")");
  }
}

void OutputDirectory::Lock() {
  const std::string& dir = options_.directory;
  bool busy = false;
  options_.ranks.on_output([&] {
    if (dir.empty()) return;
    fs::create_directories(dir);
    if (!lock_) busy = lock_.emplace(dir).busy();
  });
  if (options_.ranks.agree(busy)) throw SessionError(DirectoryInUse(flag(), dir));
}

void OutputDirectory::RemoveStaleTemporaries(const std::vector<std::string>& files,
                                             const std::vector<std::string>& trees) const {
  for (const std::string& file : files) sges::RemoveStaleTemporaries(file);
  for (const std::string& tree : trees) RemoveStaleTemporariesUnder(tree);
}

}  // namespace sges
