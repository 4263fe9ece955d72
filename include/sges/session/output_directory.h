// A session's output directory: the checks before anything is written into it, and its lock.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sges/core/output_lock.h"
#include "sges/session/output_rank.h"

namespace sges {

/// Where a session writes, and what it may do with what is there already.
struct OutputDirectoryOptions {
  std::string
      directory;    ///< The directory, locked while the session lives ("" for none: a run in file mode).
  std::string out;  ///< The output as the user gave it, for messages.
  /// The paths any of which says that the output holds a session already (a run's rows or config).
  std::vector<std::string> markers;
  std::string holds = "a run";  ///< What the markers say is there, for the refusal ("a comparison").
  /// How to go on from that refusal, for its message.
  std::string force_hint = "pass --force to overwrite it, --resume to continue it";
  bool resume = false;    ///< The session continues what is there.
  bool force = false;     ///< The session replaces what is there.
  OutputRank ranks = {};  ///< Which process touches the file system (the default: this one).
};

/// The checks and the lock of one session's output, the same for `sges run`, `sges train` and `sges compare`:
/// a fresh session refuses an output that is a file or (unless forced) holds a session, a resume takes the
/// lock before it reads anything, and no two processes write one directory. Only the output process touches
/// the file system; Open and Lock are collective. Refusals are SessionError, starting with the flag that
/// named the output.
class OutputDirectory {
 public:
  /// Takes the options; does nothing yet.
  explicit OutputDirectory(OutputDirectoryOptions options);

  /// Before anything is built. A resume locks the directory if it exists, refusing one another process
  /// holds; a fresh session refuses an output that exists and is not a directory, and, unless force, one
  /// where a marker exists.
  void Open();
  /// Makes the directory (once every option is accepted, so that a refused one leaves none) and takes its
  /// lock unless Open took it, refusing one another process holds.
  void Lock();
  /// Removes the temporaries that a killed process left of files and of every file under trees (only the
  /// session's own: a directory others share keeps theirs); call it on the output process, after Lock.
  void RemoveStaleTemporaries(const std::vector<std::string>& files,
                              const std::vector<std::string>& trees = {}) const;

  /// Returns the flag that named the output: --resume or --out.
  std::string flag() const { return options_.resume ? "--resume" : "--out"; }
  /// Returns the options.
  const OutputDirectoryOptions& options() const { return options_; }

 private:
  OutputDirectoryOptions options_;
  std::optional<OutputLock> lock_;
};

}  // namespace sges
