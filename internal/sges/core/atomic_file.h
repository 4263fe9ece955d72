// Writing files so that a crash, a full disk or a signal never leaves a half-written one in place.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sges {

/// Writes contents to path atomically: a temporary file beside it, flushed and fsynced, then renamed.
/// On any failure the previous file at path is untouched and std::runtime_error names the path and errno.
void WriteFileAtomically(const std::string& path, std::string_view contents);
/// Removes the temporaries that WriteFileAtomically(path, ...) left behind in processes that no longer exist
/// (killed between creating and renaming one): the regular files "<path>.tmp.<pid>" for which kill(pid, 0)
/// fails with ESRCH. Nothing else is touched, and a file that cannot be listed or removed is left as it is.
/// Returns the paths removed.
std::vector<std::string> RemoveStaleTemporaries(const std::string& path);
/// Removes the stale temporaries (as RemoveStaleTemporaries) of every file in dir and its subdirectories:
/// for a directory that only the caller's own program writes. Returns the paths removed.
std::vector<std::string> RemoveStaleTemporariesUnder(const std::string& dir);
/// Reads a whole file; throws std::runtime_error naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace sges
