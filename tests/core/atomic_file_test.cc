#include "sges/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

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

TEST(ReadFile, AMissingFileNamesIt) {
  try {
    ReadFile("/nonexistent/sges/file");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/sges/file'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sges
