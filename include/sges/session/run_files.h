// Where a run's files live: a directory of its own, or a CSV with its config and checkpoint beside it.
#pragma once

#include <string>
#include <vector>

namespace sges {

/// The files of one run.
struct RunFiles {
  std::string directory;            ///< The run's own directory, made if missing ("" in file mode).
  std::string rows;                 ///< The rows file, appended as the run goes (history.csv, progress.csv).
  std::string config;               ///< config.json: every resolved option, version, commit, seed.
  std::string checkpoint;           ///< The checkpoint.
  std::vector<std::string> others;  ///< More files the run writes atomically (policy.json).

  /// `sges run`'s files for out: a path ending in ".csv" is file mode (x.csv, x.config.json, x.ckpt),
  /// anything else a directory (history.csv, config.json, checkpoint.ckpt inside it).
  static RunFiles ForRun(const std::string& out);
  /// The files of a run in the directory dir: rows_name, config.json and checkpoint.ckpt in it, and others.
  static RunFiles InDirectory(const std::string& dir, const std::string& rows_name,
                              const std::vector<std::string>& others = {});
};

}  // namespace sges
