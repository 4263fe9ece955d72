#include "sges/session/output_directory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "dead_pid.h"
#include "scratch_dir.h"
#include "sges/session/session_error.h"
#include "throws.h"

namespace sges {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return sges_test::EmptyScratchDir("output_directory_test", name); }

// A comparison's output: its own words for what it holds and how to replace it.
OutputDirectoryOptions Comparison(const fs::path& dir) {
  return {.directory = dir.string(),
          .out = dir.string(),
          .markers = {(dir / "compare.json").string(), (dir / "runs").string()},
          .holds = "a comparison",
          .force_hint = "pass --force to replace it"};
}

// The message of the refusal that f throws ("" if none).
std::string Refusal(const std::function<void()>& f) { return sges_test::InvalidArgumentMessage(f); }

TEST(OutputDirectory, AFreshSessionRefusesAnOutputWithAMarkerUnlessForced) {
  const fs::path dir = Dir("held");
  OutputDirectory(Comparison(dir)).Open();  // nothing there
  fs::create_directories(dir / "runs");
  EXPECT_EQ(Refusal([&] { OutputDirectory(Comparison(dir)).Open(); }),
            "--out: '" + dir.string() + "' already holds a comparison (pass --force to replace it)");
  EXPECT_THROW(OutputDirectory(Comparison(dir)).Open(), SessionError);
  OutputDirectoryOptions forced = Comparison(dir);
  forced.force = true;
  EXPECT_EQ(Refusal([&] { OutputDirectory(forced).Open(); }), "");
  // Other files in the directory say nothing.
  fs::remove_all(dir / "runs");
  std::ofstream(dir / "notes.txt") << "x";
  EXPECT_EQ(Refusal([&] { OutputDirectory(Comparison(dir)).Open(); }), "");
}

TEST(OutputDirectory, AFreshSessionRefusesAFileEvenForced) {
  const fs::path dir = Dir("file");
  fs::create_directories(dir.parent_path());
  std::ofstream(dir) << "x";
  OutputDirectoryOptions forced = Comparison(dir);
  forced.force = true;
  EXPECT_EQ(Refusal([&] { OutputDirectory(forced).Open(); }),
            "--out: '" + dir.string() + "' exists and is not a directory");
  fs::remove(dir);
}

TEST(OutputDirectory, LockMakesTheDirectoryAndRefusesOneAnotherHolds) {
  const fs::path dir = Dir("lock") / "nested";
  OutputDirectory first(Comparison(dir));
  first.Open();
  EXPECT_FALSE(fs::exists(dir));  // Open makes nothing
  first.Lock();
  EXPECT_TRUE(fs::is_directory(dir));
  OutputDirectory second(Comparison(dir));
  second.Open();
  EXPECT_EQ(Refusal([&] { second.Lock(); }), DirectoryInUse("--out", dir));
  // A resume takes the lock in Open, before it reads anything.
  OutputDirectoryOptions resume = Comparison(dir);
  resume.resume = true;
  EXPECT_EQ(Refusal([&] { OutputDirectory(resume).Open(); }), DirectoryInUse("--resume", dir));
}

TEST(OutputDirectory, AResumeHoldsTheLockFromOpenOn) {
  const fs::path dir = Dir("resume");
  fs::create_directories(dir);
  OutputDirectoryOptions resume = Comparison(dir);
  resume.resume = true;
  OutputDirectory session(resume);
  session.Open();
  OutputDirectoryOptions fresh = Comparison(dir);
  fresh.force = true;
  OutputDirectory other(fresh);
  other.Open();
  EXPECT_EQ(Refusal([&] { other.Lock(); }), DirectoryInUse("--out", dir));
  EXPECT_EQ(Refusal([&] { session.Lock(); }), "");  // its own lock
}

TEST(OutputDirectory, WithoutADirectoryNothingIsLocked) {
  const fs::path dir = Dir("none");
  OutputDirectoryOptions file_mode = Comparison(dir);
  file_mode.directory = "";
  OutputDirectory a(file_mode), b(file_mode);
  a.Open();
  a.Lock();
  b.Open();
  EXPECT_EQ(Refusal([&] { b.Lock(); }), "");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(OutputDirectory, RemovesTheStaleTemporariesOfItsOwnFilesOnly) {
  const fs::path dir = Dir("stale");
  fs::create_directories(dir / "runs" / "sphere");
  const std::string dead = std::to_string(sges_test::DeadPid()), live = std::to_string(::getpid());
  const std::vector<fs::path> stale = {dir / ("compare.json.tmp." + dead),
                                       dir / "runs" / "sphere" / ("history.csv.tmp." + dead)};
  const std::vector<fs::path> kept = {dir / ("compare.json.tmp." + live), dir / ("notes.txt.tmp." + dead)};
  for (const auto& path : stale) std::ofstream(path) << "x";
  for (const auto& path : kept) std::ofstream(path) << "x";
  OutputDirectory session(Comparison(dir));
  session.Lock();
  session.RemoveStaleTemporaries({(dir / "compare.json").string()}, {(dir / "runs").string()});
  for (const auto& path : stale) EXPECT_FALSE(fs::exists(path)) << path;
  for (const auto& path : kept) EXPECT_TRUE(fs::exists(path)) << path;
}

}  // namespace
}  // namespace sges
