// An exclusive lock on a run's output directory, so that two sges processes never write one run at once.
#pragma once

#include <filesystem>
#include <string>

namespace sges::cli {

/// Holds an advisory lock (flock) on an output directory until destroyed or the process ends, however.
///
/// Where the file system cannot lock (some network file systems), nothing is locked and nothing fails.
class OutputLock {
 public:
  /// Locks dir, which must exist; throws UsageError naming flag if another process holds the lock.
  OutputLock(const std::filesystem::path& dir, const std::string& flag);
  /// Releases the lock.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace sges::cli
