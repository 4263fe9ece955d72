#include "sges/session/run_session.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "scratch_dir.h"
#include "sges/checkpoint.h"
#include "sges/core/atomic_file.h"
#include "sges/session/session_error.h"

namespace sges {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return sges_test::EmptyScratchDir("run_session_test", name); }

SessionOptions InDir(const fs::path& dir, int checkpoint_every = 0) {
  return {.command = "run",
          .out = dir.string(),
          .files = RunFiles::InDirectory(dir.string(), "history.csv"),
          .budget_keys = {"budget"},
          .free_keys = {"threads"},
          .checkpoint_every = checkpoint_every};
}

const nlohmann::json kOptions = {{"budget", 100.0}, {"threads", 1}, {"seed", 3}};

TEST(RunSession, AFreshRunRefusesAnOutputThatHoldsOneUnlessForced) {
  const fs::path dir = Dir("fresh");
  RunSession(InDir(dir)).Open();  // nothing there
  fs::create_directories(dir);
  std::ofstream(dir / "history.csv") << "x";
  try {
    RunSession(InDir(dir)).Open();
    ADD_FAILURE() << "not refused";
  } catch (const SessionError& e) {
    EXPECT_EQ(std::string(e.what()), "--out: '" + dir.string() +
                                         "' already holds a run (pass --force to overwrite it, --resume to "
                                         "continue it)");
  }
  SessionOptions forced = InDir(dir);
  forced.force = true;
  EXPECT_NO_THROW(RunSession(forced).Open());
}

TEST(RunSession, BeginWritesTheConfigAndLocksTheDirectory) {
  const fs::path dir = Dir("begin");
  RunSession first(InDir(dir));
  first.Open();
  first.Begin(3, kOptions, {{"commit", "abc"}});
  const nlohmann::json config = nlohmann::json::parse(ReadFile((dir / "config.json").string()));
  EXPECT_EQ(config.at("command"), "run");
  EXPECT_EQ(config.at("seed"), 3);
  EXPECT_EQ(config.at("commit"), "abc");
  EXPECT_EQ(config.at("options"), kOptions);
  SessionOptions again = InDir(dir);
  again.force = true;
  RunSession second(again);
  second.Open();
  try {
    second.Lock();
    ADD_FAILURE() << "a directory another session holds was not refused";
  } catch (const SessionError& e) {
    EXPECT_EQ(std::string(e.what()), DirectoryInUse("--out", dir));
  }
}

TEST(RunSession, AResumeChecksTheCheckpointBelongsToTheRun) {
  const fs::path dir = Dir("belongs");
  {
    RunSession run(InDir(dir));
    run.Open();
    run.Begin(3, kOptions);
    run.FinalCheckpoint([] { return nlohmann::json{{"state", 1}}; });
  }
  SessionOptions resume = InDir(dir);
  resume.resume = true;
  {
    RunSession session(resume);
    session.Open();
    EXPECT_EQ(session.checkpoint().at("state"), 1);
    EXPECT_EQ(session.checkpoint().at("kind"), "run");
    nlohmann::json other = kOptions;
    other["budget"] = 500.0;  // a budget key
    other["threads"] = 4;     // a free key
    EXPECT_NO_THROW(session.CheckBelongs(other));
    other["seed"] = 4;
    EXPECT_THROW(session.CheckBelongs(other), CheckpointError);
    // While it holds the directory, another resume is refused.
    EXPECT_THROW(RunSession(resume).Open(), SessionError);
  }
  SessionOptions train = resume;
  train.command = "train";
  RunSession wrong_kind(train);
  wrong_kind.Open();
  EXPECT_THROW(wrong_kind.CheckBelongs(kOptions), CheckpointError);
}

// A resume rewrites config.json only when its budget changed.
TEST(RunSession, AResumeRecordsANewBudgetOnly) {
  const fs::path dir = Dir("budget");
  {
    RunSession run(InDir(dir));
    run.Open();
    run.Begin(3, kOptions);
    run.FinalCheckpoint([] { return nlohmann::json::object(); });
  }
  SessionOptions resume = InDir(dir);
  resume.resume = true;
  fs::remove(dir / "config.json");
  {
    RunSession same(resume);
    same.Open();
    same.Begin(3, kOptions);
  }
  EXPECT_FALSE(fs::exists(dir / "config.json"));
  nlohmann::json larger = kOptions;
  larger["budget"] = 500.0;
  RunSession grown(resume);
  grown.Open();
  grown.Begin(3, larger);
  EXPECT_EQ(nlohmann::json::parse(ReadFile((dir / "config.json").string())).at("options").at("budget"),
            500.0);
}

// With a checkpoint due every iteration, a state is made only when the writer can take it, and every state
// made is written: none is serialized to be dropped. The last one is always written.
TEST(RunSession, CheckpointsCoalesceWhileTheWriterIsBusy) {
  const fs::path dir = Dir("coalesce");
  SessionOptions options = InDir(dir, /*checkpoint_every=*/1);
  options.checkpoint_share = 0;  // the writer alone decides
  RunSession session(options);
  session.Open();
  session.Begin(3, kOptions);
  int made = 0;
  const int iterations = 2000;
  for (int i = 1; i <= iterations; ++i) {
    if (session.CheckpointDue(i)) {
      session.Checkpoint([&] {
        ++made;
        return nlohmann::json{{"iteration", i}, {"payload", std::vector<double>(20'000, 1.0)}};
      });
    }
  }
  session.FinalCheckpoint([&] { return nlohmann::json{{"iteration", iterations + 1}}; });
  EXPECT_GE(made, 1);
  EXPECT_LT(made, iterations);  // the writer, fsyncing, cannot keep up with a loop that does nothing else
  EXPECT_EQ(session.checkpoints_written(), made + 1);
  EXPECT_EQ(ReadCheckpoint((dir / "checkpoint.ckpt").string()).at("iteration"), iterations + 1);
}

TEST(RunSession, ACheckpointIsDueEveryNIterationsAndOwedWhileTheWriterIsBusy) {
  const fs::path dir = Dir("due");
  SessionOptions options = InDir(dir, /*checkpoint_every=*/10);
  options.checkpoint_share = 0;  // the writer alone decides
  RunSession session(options);
  session.Open();
  session.Begin(3, kOptions);
  EXPECT_FALSE(session.CheckpointDue(9));
  EXPECT_TRUE(session.CheckpointDue(10));
  session.Checkpoint([] { return nlohmann::json{{"payload", std::vector<double>(2'000'000, 1.0)}}; });
  // Busy with 18 MB: the checkpoint of iteration 20 is owed, and taken at the first iteration after the
  // writer is free.
  const bool owed = !session.CheckpointDue(20);
  if (owed) {
    while (!session.CheckpointDue(21)) {
    }
  }
  EXPECT_FALSE(session.CheckpointDue(22));
  RunSession none(InDir(Dir("none"), /*checkpoint_every=*/0));
  EXPECT_FALSE(none.CheckpointDue(10));
}

// checkpoint_share bounds the run thread's time in making states: after a state that took s seconds, none
// is made for s / share seconds, whatever the writer's speed; the owed checkpoint comes once that has passed.
TEST(RunSession, AStateIsMadeNoSoonerThanItsCostOverTheShareAfterThePreviousOne) {
  using Clock = std::chrono::steady_clock;
  SessionOptions options = InDir(Dir("share"), /*checkpoint_every=*/1);
  options.checkpoint_share = 0.05;
  RunSession session(options);
  session.Open();
  session.Begin(3, kOptions);
  std::vector<std::pair<Clock::time_point, Clock::time_point>> made;  // when each state began and ended
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  for (int i = 1; made.size() < 4 && Clock::now() < give_up; ++i) {
    if (!session.CheckpointDue(i)) continue;
    session.Checkpoint([&] {
      const auto start = Clock::now();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a state that costs at least 2 ms
      made.emplace_back(start, Clock::now());
      return nlohmann::json{{"iteration", i}};
    });
  }
  ASSERT_EQ(made.size(), 4u) << "fewer than 4 states in 60 s";
  for (std::size_t k = 1; k < made.size(); ++k) {
    const auto cost = made[k - 1].second - made[k - 1].first;
    EXPECT_GE(made[k].first - made[k - 1].second, cost / options.checkpoint_share) << "state " << k;
  }
  session.FinalCheckpoint([] { return nlohmann::json{{"iteration", 0}}; });
  EXPECT_EQ(session.checkpoints_written(), 5);
}

TEST(RunSession, WithoutFilesEveryStepIsANoOp) {
  RunSession session({.command = "run", .checkpoint_every = 1});
  EXPECT_FALSE(session.has_output());
  session.Open();
  session.Begin(1, kOptions);
  EXPECT_FALSE(session.CheckpointDue(1));
  session.FinalCheckpoint([] { return nlohmann::json::object(); });
  EXPECT_EQ(session.Seed(42), 42u);
}

TEST(RunFiles, ForRunIsFileModeForACsvAndADirectoryOtherwise) {
  const RunFiles file = RunFiles::ForRun("out/a.csv");
  EXPECT_EQ(file.directory, "");
  EXPECT_EQ(file.config, "out/a.config.json");
  EXPECT_EQ(file.checkpoint, "out/a.ckpt");
  const RunFiles dir = RunFiles::ForRun("out/run//");
  EXPECT_EQ(dir.directory, "out/run");
  EXPECT_EQ(dir.rows, "out/run/history.csv");
}

}  // namespace
}  // namespace sges
