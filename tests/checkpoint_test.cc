#include "sges/checkpoint.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

#include "scratch_dir.h"
#include "sges/core/atomic_file.h"

namespace sges {
namespace {

nlohmann::json SmallState() {
  return {{"kind", "run"}, {"x", {1.0, -2.5, 1e-300, 0.1}}, {"iteration", 12}, {"nan", std::nan("")}};
}

TEST(Checkpoint, RoundTripsEveryDoubleBitForBit) {
  const nlohmann::json state = {{"v", {0.1, 1.0 / 3.0, -0.0, 5e-324, 1.7976931348623157e308}}};
  const nlohmann::json back = DecodeCheckpoint(EncodeCheckpoint(state));
  for (int i = 0; i < 5; ++i) {
    const double a = state["v"][i].get<double>(), b = back["v"][i].get<double>();
    EXPECT_EQ(std::memcmp(&a, &b, sizeof(double)), 0) << i;
  }
  EXPECT_TRUE(std::isnan(DecodeCheckpoint(EncodeCheckpoint(SmallState()))["nan"].get<double>()));
}

TEST(Checkpoint, EveryTruncationIsRejected) {
  const std::string bytes = EncodeCheckpoint(SmallState());
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    EXPECT_THROW(DecodeCheckpoint(std::string_view(bytes).substr(0, cut)), CheckpointError) << cut;
  }
}

TEST(Checkpoint, EveryFlippedByteIsRejected) {
  const std::string bytes = EncodeCheckpoint(SmallState());
  for (size_t at = 0; at < bytes.size(); ++at) {
    for (unsigned char mask : {0x01, 0x80, 0xff}) {
      std::string bad = bytes;
      bad[at] = static_cast<char>(bad[at] ^ mask);
      EXPECT_THROW(DecodeCheckpoint(bad), CheckpointError) << at;
    }
  }
}

TEST(Checkpoint, OtherVersionIsRejectedNamingIt) {
  std::string bytes = EncodeCheckpoint(SmallState());
  bytes[8] = 7;  // version field, little-endian
  try {
    DecodeCheckpoint(bytes);
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(": checkpoint format version 7, this sges reads version " +
                                         std::to_string(kCheckpointVersion)),
              std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, MissingFileIsACheckpointError) {
  EXPECT_THROW(ReadCheckpoint("/nonexistent/dir/ckpt"), CheckpointError);
}

TEST(Checkpoint, AFullDiskKeepsThePreviousCheckpoint) {
  // RLIMIT_FSIZE makes write() fail with EFBIG past 4 KiB, as a full disk would fail it mid-file.
  const auto dir = sges_test::ScratchDir("sges_ckpt");
  const std::string path = (dir / "run.ckpt").string();
  const nlohmann::json before = {{"kind", "run"}, {"x", {1.0, -2.5}}};
  WriteCheckpoint(path, before);
  const pid_t child = fork();
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &limit);
    nlohmann::json big = {{"payload", std::vector<double>(10000, 1.5)}};
    try {
      WriteCheckpoint(path, big);
    } catch (const std::runtime_error&) {
      _exit(3);  // the write failed, as expected
    }
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(ReadCheckpoint(path), before);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "run.ckpt") << "left behind: " << e.path();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sges
