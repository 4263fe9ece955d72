// An exclusive lock on a run's output directory, so that two sges processes never write one run at once.
#pragma once

#include <filesystem>
#include <string>

namespace sges {

/// Tries to take an advisory lock (flock) on an output directory, held until destroyed or the process ends,
/// however it ends.
///
/// Where the directory cannot be opened or the file system cannot lock (some network file systems), nothing
/// is locked and busy() is false: the lock only ever refuses because another process holds it.
class OutputLock {
 public:
  /// Tries to lock dir.
  explicit OutputLock(const std::filesystem::path& dir);
  /// Releases the lock.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// Returns true if another process holds the lock.
  bool busy() const { return busy_; }

 private:
  int fd_ = -1;
  bool busy_ = false;
};

/// Returns the usage error for a directory another process holds, naming the flag that gave it.
std::string DirectoryInUse(const std::string& flag, const std::filesystem::path& dir);

}  // namespace sges
