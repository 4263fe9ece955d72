#include "sges/core/output_lock.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "scratch_dir.h"

namespace sges {
namespace {

TEST(OutputLock, ASecondLockOnTheDirectoryIsBusyUntilTheFirstIsReleased) {
  const auto dir = sges_test::ScratchDir("output_lock_test") / "busy";
  std::filesystem::create_directories(dir);
  std::optional<OutputLock> first(dir);
  EXPECT_FALSE(first->busy());
  EXPECT_TRUE(OutputLock(dir).busy());  // flock is per open file: a second one in this process conflicts too
  first.reset();
  EXPECT_FALSE(OutputLock(dir).busy());
}

TEST(OutputLock, ADirectoryThatCannotBeOpenedIsNotBusy) {
  EXPECT_FALSE(OutputLock(sges_test::ScratchDir("output_lock_test") / "missing").busy());
}

TEST(DirectoryInUse, NamesTheFlagAndTheDirectory) {
  EXPECT_EQ(DirectoryInUse("--out", "runs/a"),
            "--out: 'runs/a' is in use by another sges process (wait for it to end)");
}

}  // namespace
}  // namespace sges
