#include "sges/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace sges {
namespace {

[[noreturn]] void Fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(err));
}

// A failure on the temporary file names the file the caller asked for first.
[[noreturn]] void FailTemporary(const std::string& what, const std::string& path, const std::string& tmp,
                                int err) {
  throw std::runtime_error("cannot write '" + path + "' (" + what + " its temporary '" + tmp +
                           "'): " + std::strerror(err));
}

constexpr std::string_view kTemporaryInfix = ".tmp.";

// The temporary that the process pid writes path through.
std::string TemporaryPath(const std::string& path, pid_t pid) {
  return path + std::string(kTemporaryInfix) + std::to_string(pid);
}

// Splits a file name "<target>.tmp.<pid>" as TemporaryPath makes it (pid in plain decimal, from 1 to the
// largest pid_t); returns false for any other name.
bool SplitTemporaryName(std::string_view name, std::string_view* target, pid_t* pid) {
  const auto at = name.rfind(kTemporaryInfix);
  if (at == std::string_view::npos || at == 0) return false;
  const std::string_view digits = name.substr(at + kTemporaryInfix.size());
  if (digits.empty() || digits.front() == '0') return false;
  long long value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size() || value < 1 || value > INT_MAX)
    return false;
  *target = name.substr(0, at);
  *pid = static_cast<pid_t>(value);
  return true;
}

// Whether pid is no process at all: kill(pid, 0) says ESRCH (EPERM is a live process of another user).
bool IsDeadProcess(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

// Removes entry if it is a regular file named "<target>.tmp.<pid>" with a dead pid and, unless wanted is
// empty, the target wanted; appends it to removed.
void RemoveIfStale(const std::filesystem::directory_entry& entry, std::string_view wanted,
                   std::vector<std::string>* removed) {
  std::error_code error;
  if (entry.symlink_status(error).type() != std::filesystem::file_type::regular) return;
  const std::string name = entry.path().filename().string();
  std::string_view target;
  pid_t pid;
  if (!SplitTemporaryName(name, &target, &pid) || (!wanted.empty() && target != wanted)) return;
  if (IsDeadProcess(pid) && std::filesystem::remove(entry.path(), error)) {
    removed->push_back(entry.path().string());
  }
}

}  // namespace

std::vector<std::string> RemoveStaleTemporaries(const std::string& path) {
  std::vector<std::string> removed;
  const std::filesystem::path target(path);
  const std::string name = target.filename().string();
  if (name.empty()) return removed;
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  std::error_code error;
  for (std::filesystem::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    RemoveIfStale(*it, name, &removed);
  }
  return removed;
}

std::vector<std::string> RemoveStaleTemporariesUnder(const std::string& dir) {
  std::vector<std::string> removed;
  std::error_code error;
  for (std::filesystem::recursive_directory_iterator
           it(dir, std::filesystem::directory_options::skip_permission_denied, error),
       end;
       !error && it != end; it.increment(error)) {
    RemoveIfStale(*it, "", &removed);
  }
  return removed;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::string tmp = TemporaryPath(path, ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) FailTemporary("cannot create", path, tmp, errno);
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      FailTemporary("cannot write", path, tmp, err);
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    FailTemporary("cannot flush", path, tmp, err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    FailTemporary("cannot close", path, tmp, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail("cannot rename onto", path, err);
  }
}

std::string ReadFile(const std::string& path) {
  // An ifstream opens a directory and then reads nothing, which would pass for an empty file.
  if (std::error_code ec; std::filesystem::is_directory(path, ec))
    throw std::runtime_error("cannot read '" + path + "': " + std::strerror(EISDIR));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "'");
  return ss.str();
}

}  // namespace sges
