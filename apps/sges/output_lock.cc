#include "output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include "commands.h"

namespace sges::cli {

OutputLock::OutputLock(const std::filesystem::path& dir, const std::string& flag) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return;  // nothing to lock: the caller's own checks report a missing directory
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (error == EWOULDBLOCK) {
    throw UsageError(flag + ": '" + dir.string() +
                     "' is in use by another sges process (wait for it to end)");
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace sges::cli
