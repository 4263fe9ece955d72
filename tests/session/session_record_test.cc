#include "sges/session/session_record.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scratch_dir.h"
#include "sges/config.h"
#include "sges/core/atomic_file.h"

namespace sges {
namespace {

TEST(SessionRecord, HoldsTheCommandVersionOptionsAndTheExtraFields) {
  const nlohmann::json options = {{"budget", 100}, {"funcs", "sphere"}};
  const nlohmann::json record = SessionRecord("compare", options, {{"status", "running"}});
  EXPECT_EQ(
      record,
      (nlohmann::json{
          {"command", "compare"}, {"version", SGES_VERSION}, {"options", options}, {"status", "running"}}));
  EXPECT_EQ(SessionRecord("run", options).size(), 3u);
}

TEST(SessionRecord, IsWrittenIndentedWithAFinalNewline) {
  const std::string path = (sges_test::ScratchDir("session_record_test") / "compare.json").string();
  const nlohmann::json record = SessionRecord("run", {{"seed", 3}});
  WriteSessionRecord(path, record);
  EXPECT_EQ(ReadFile(path), record.dump(2) + "\n");
  WriteSessionRecord(path, SessionRecord("run", {{"seed", 4}}));  // replaces it
  EXPECT_EQ(nlohmann::json::parse(ReadFile(path)).at("options").at("seed"), 4);
}

}  // namespace
}  // namespace sges
