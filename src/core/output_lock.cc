#include "sges/core/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

namespace sges {

OutputLock::OutputLock(const std::filesystem::path& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // not inherited by gnuplot
  if (fd_ < 0) return;
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  busy_ = errno == EWOULDBLOCK;
  ::close(fd_);
  fd_ = -1;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::string DirectoryInUse(const std::string& flag, const std::filesystem::path& dir) {
  return flag + ": '" + dir.string() + "' is in use by another sges process (wait for it to end)";
}

}  // namespace sges
