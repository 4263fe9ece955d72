#include "sges/session/checkpoint_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "scratch_dir.h"
#include "sges/checkpoint.h"

namespace sges {
namespace {

namespace fs = std::filesystem;

std::string Path(const std::string& name) {
  const fs::path dir = sges_test::ScratchDir("checkpoint_writer_test");
  fs::remove(dir / name);
  return (dir / name).string();
}

TEST(CheckpointWriter, WritesTheEnvelopeWithTheStateOffered) {
  const std::string path = Path("offer.ckpt");
  CheckpointWriter writer(path, {{"format", "sges-checkpoint"}, {"kind", "run"}});
  EXPECT_EQ(writer.written(), 0);
  writer.Offer({{"iteration", 7}});
  writer.Wait();
  EXPECT_FALSE(writer.Busy());
  EXPECT_EQ(writer.written(), 1);
  const nlohmann::json expected = {{"format", "sges-checkpoint"}, {"kind", "run"}, {"iteration", 7}};
  EXPECT_EQ(ReadCheckpoint(path), expected);
}

// The last checkpoint is written once the background one has landed: a large state offered just before a
// small last one never replaces it (nor do the two share the temporary file).
TEST(CheckpointWriter, TheLastCheckpointIsWrittenAfterTheBackgroundOne) {
  const std::string path = Path("last.ckpt");
  CheckpointWriter writer(path);
  for (int round = 0; round < 5; ++round) {
    writer.Offer({{"iteration", 1}, {"payload", std::vector<double>(2'000'000, 0.5)}});
    writer.WriteNow({{"iteration", 2}});
    EXPECT_EQ(ReadCheckpoint(path), (nlohmann::json{{"iteration", 2}})) << round;
  }
  EXPECT_EQ(writer.written(), 10);
}

TEST(CheckpointWriter, OfferingWhileBusyIsRefused) {
  CheckpointWriter writer(Path("busy.ckpt"));
  writer.Offer({{"payload", std::vector<double>(2'000'000, 0.5)}});
  // The write of 18 MB with its fsync takes milliseconds; if it has already ended, there is nothing to check.
  if (writer.Busy()) {
    EXPECT_THROW(writer.Offer({{"iteration", 2}}), std::logic_error);
  }
  writer.Wait();
  EXPECT_NO_THROW(writer.Offer({{"iteration", 3}}));
}

// A background write that fails is reported by the next call, once, naming the file.
TEST(CheckpointWriter, ABackgroundWriteErrorIsThrownOnceNamingTheFile) {
  const std::string path = (fs::path(Path("unused")).parent_path() / "missing" / "run.ckpt").string();
  CheckpointWriter writer(path);
  writer.Offer({{"iteration", 1}});
  writer.Wait();
  EXPECT_EQ(writer.written(), 0);
  try {
    writer.Offer({{"iteration", 2}});
    ADD_FAILURE() << "the failed write was not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + path + "'"), std::string::npos) << e.what();
  }
  writer.Wait();
  // The second failure is reported by WriteNow, which then fails itself.
  EXPECT_THROW(writer.WriteNow({{"iteration", 3}}), std::runtime_error);
  EXPECT_THROW(writer.WriteNow({{"iteration", 3}}), std::runtime_error);
  EXPECT_NO_THROW(writer.ThrowIfFailed());
}

}  // namespace
}  // namespace sges
