#include "sges/core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dead_pid.h"
#include "scratch_dir.h"

namespace sges {
namespace {

TEST(WriteFileAtomically, WritesAndReplacesTheWholeFile) {
  const std::string path = (sges_test::ScratchDir("atomic_file_test") / "a.txt").string();
  WriteFileAtomically(path, "first version");
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
}

TEST(WriteFileAtomically, AFailureNamesTheFileAskedFor) {
  const std::string path = (sges_test::ScratchDir("atomic_file_test") / "missing" / "b.txt").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    // The path the caller gave comes first; the temporary one is only the detail.
    EXPECT_EQ(what.find("cannot write '" + path + "'"), 0u) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The temporaries of a killed process go; those of live processes, of other files, and anything not named as
// WriteFileAtomically names them stay.
TEST(RemoveStaleTemporaries, RemovesOnlyTheTemporariesOfDeadProcesses) {
  namespace fs = std::filesystem;
  const fs::path dir = sges_test::EmptyScratchDir("atomic_file_test", "stale");
  fs::create_directories(dir / "sub");
  const std::string dead = std::to_string(sges_test::DeadPid());
  ASSERT_EQ(::kill(sges_test::DeadPid(), 0), -1);
  ASSERT_EQ(errno, ESRCH);
  const std::string live = std::to_string(::getpid());
  const std::vector<std::string> stale = {"h.csv.tmp." + dead, "h.csv.tmp.2147483647"};
  const std::vector<std::string> kept = {"h.csv",
                                         "h.csv.tmp." + live,
                                         "other.csv.tmp." + dead,
                                         "h.csv.tmp.0",
                                         "h.csv.tmp.0" + dead,
                                         "h.csv.tmp." + dead + "x",
                                         "h.csv.tmp.",
                                         "h.csv.tmp.2147483648",
                                         "h.csv.tmp.-" + dead,
                                         "h.csv.old." + dead};
  for (const auto& name : stale) std::ofstream(dir / name) << "x";
  for (const auto& name : kept) std::ofstream(dir / name) << "x";
  std::ofstream(dir / "sub" / ("h.csv.tmp." + dead)) << "x";  // not beside the file
  fs::create_directory(dir / ("h.csv.tmp.1" + dead));         // not a regular file
  fs::create_symlink(dir / "h.csv", dir / ("h.csv.tmp.2" + dead));

  std::vector<std::string> removed = RemoveStaleTemporaries((dir / "h.csv").string());
  std::sort(removed.begin(), removed.end());
  std::vector<std::string> expected = {(dir / stale[0]).string(), (dir / stale[1]).string()};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(removed, expected);
  for (const auto& name : stale) EXPECT_FALSE(fs::exists(dir / name)) << name;
  for (const auto& name : kept) EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_TRUE(fs::exists(dir / "sub" / ("h.csv.tmp." + dead)));
  EXPECT_TRUE(fs::is_directory(dir / ("h.csv.tmp.1" + dead)));
  EXPECT_TRUE(fs::is_symlink(dir / ("h.csv.tmp.2" + dead)));
  EXPECT_TRUE(RemoveStaleTemporaries((dir / "h.csv").string()).empty());
  EXPECT_TRUE(RemoveStaleTemporaries((dir / "missing" / "h.csv").string()).empty());

  // Under a directory: every file's, in subdirectories too; still only dead processes' regular files.
  removed = RemoveStaleTemporariesUnder(dir.string());
  std::sort(removed.begin(), removed.end());
  expected = {(dir / ("other.csv.tmp." + dead)).string(), (dir / "sub" / ("h.csv.tmp." + dead)).string()};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(removed, expected);
  for (const auto& name : kept) {
    if (name != "other.csv.tmp." + dead) {
      EXPECT_TRUE(fs::exists(dir / name)) << name;
    }
  }
  EXPECT_TRUE(fs::is_directory(dir / ("h.csv.tmp.1" + dead)));
  EXPECT_TRUE(fs::is_symlink(dir / ("h.csv.tmp.2" + dead)));
  fs::remove_all(dir);
}

// A temporary of this process (a write under way) is not stale; one of a process that has exited is.
TEST(RemoveStaleTemporaries, AnExitedChildIsDeadAndThisProcessIsLive) {
  const std::string path = (sges_test::ScratchDir("atomic_file_test") / "c.txt").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  std::ofstream(path + ".tmp." + std::to_string(child)) << "x";
  std::ofstream(path + ".tmp." + std::to_string(::getpid())) << "x";
  EXPECT_EQ(RemoveStaleTemporaries(path), std::vector<std::string>{path + ".tmp." + std::to_string(child)});
  EXPECT_TRUE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
  std::filesystem::remove(path + ".tmp." + std::to_string(::getpid()));
}

TEST(ReadFile, AMissingFileNamesIt) {
  try {
    ReadFile("/nonexistent/sges/file");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/sges/file'"), std::string::npos) << e.what();
  }
}

// An ifstream opens a directory and reads nothing from it: it passed for an empty file.
TEST(ReadFile, ADirectoryIsRefusedNotReadAsEmpty) {
  const std::string dir = ::testing::TempDir();
  try {
    ReadFile(dir);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read '" + dir + "': Is a directory");
  }
}

}  // namespace
}  // namespace sges
