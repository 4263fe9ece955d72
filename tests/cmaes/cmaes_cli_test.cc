// End-to-end: `sges run --algo cmaes|sep-cmaes`, its flags, its config file and its errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "scratch_dir.h"
#include "sges/checkpoint.h"

namespace {

using sges_test::Outcome;
using sges_test::Sges;

// The CSV's lines without the seconds column.
std::vector<std::string> Rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

class CmaesCli : public ::testing::TestWithParam<const char*> {};

TEST_P(CmaesCli, RunsAndItsConfigReRunsTheSameHistory) {
  const std::string algo = GetParam();
  const auto dir = sges_test::EmptyScratchDir("sges_cmaes_cli", algo);
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "run.csv").string();
  Outcome o = Sges("run --algo " + algo +
                   " --func rosenbrock --dim 10 --budget 3000 --seed 2016 --cmaes-pop 10 --sigma 0.5 "
                   "--eigen-gap 2 --cmaes-threads 2 --out " +
                   csv);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("algo=" + algo), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("evaluations=3000"), std::string::npos) << o.output;  // 300 iterations of 10
  const std::vector<std::string> first = Rows(csv);
  EXPECT_EQ(first.size(), 302u);  // header, the start and 300 iterations
  std::ifstream config(dir / "run.config.json");
  const std::string text((std::istreambuf_iterator<char>(config)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"lambda\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"eigen-gap\""), std::string::npos) << text;
  // The config re-runs the same history (with one thread for the products: the history is the same).
  const std::string again = (dir / "again.csv").string();
  o = Sges("run --config " + (dir / "run.config.json").string() + " --cmaes-threads 1 --out " + again);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(Rows(again), first);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BothVariants, CmaesCli, ::testing::Values("cmaes", "sep-cmaes"));

// sges run --out DIR with the flags of a Rosenbrock run in dimension 10 (lambda 10, 100 evaluations per
// 10 iterations), on which CMA-ES's condition number passes 1e3 after 432 iterations (measured, GCC 12).
std::string RosenbrockRun(const std::string& algo, const std::string& more) {
  return "run --algo " + algo + " --func rosenbrock --dim 10 --seed 1 --cmaes-pop 10 --sigma 0.5 " + more;
}

TEST(CmaesCliStop, MaxConditionEndsTheRunWithStatusZeroAndResumeLeavesItAsItIs) {
  const auto dir = sges_test::EmptyScratchDir("sges_cmaes_cli", "stop");
  Outcome o = Sges(RosenbrockRun("cmaes", "--budget 10000 --cmaes-max-cond 1e3 --out " + dir.string()));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("termination=strategy_stopped"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("sges run: the strategy stopped: Cmaes: condition number of C "), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find(" > max_condition 1000 at iteration "), std::string::npos) << o.output;
  const std::vector<std::string> rows = Rows(dir / "history.csv");
  // Header and row 0, then one row per iteration: ended before the 1000 the budget allows (432 measured).
  EXPECT_GT(rows.size(), 2u + 400u);
  EXPECT_LT(rows.size(), 2u + 460u);
  EXPECT_NE(sges_test::ReadFile(dir / "config.json").find("\"cmaes-max-cond\": 1000.0"), std::string::npos);
  // Finished: --resume, even with a larger budget, leaves it as it is (as a reached target does).
  o = Sges("run --resume " + dir.string() + " --budget 20000");
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("is already complete (strategy_stopped); Cmaes: condition number of C "),
            std::string::npos)
      << o.output;
  EXPECT_EQ(Rows(dir / "history.csv"), rows);
  // Another limit is another run.
  o = Sges("run --resume " + dir.string() + " --cmaes-max-cond 0");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "belongs to another run"));
  // With the stop off, the same run spends its budget, along the same path until the stop.
  const auto off = sges_test::EmptyScratchDir("sges_cmaes_cli", "stop-off");
  o = Sges(RosenbrockRun("cmaes", "--budget 10000 --cmaes-max-cond 0 --out " + off.string()));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("termination=budget_exhausted"), std::string::npos) << o.output;
  const std::vector<std::string> all = Rows(off / "history.csv");
  ASSERT_EQ(all.size(), 1002u);
  EXPECT_TRUE(std::equal(rows.begin(), rows.end(), all.begin()));
  // sep-CMA-ES's variances pass a condition number of 10 after 49 iterations here.
  o = Sges(RosenbrockRun("sep-cmaes", "--budget 10000 --cmaes-max-cond 10"));
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("termination=strategy_stopped"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("SepCmaes: condition number of C "), std::string::npos) << o.output;
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(off);
}

// A run recorded before --cmaes-max-cond existed (no such key in its config.json nor in its checkpoint's
// options) resumes, with the default limit.
TEST(CmaesCliStop, RunRecordedWithoutTheKeyResumesWithTheDefault) {
  const auto dir = sges_test::EmptyScratchDir("sges_cmaes_cli", "old");
  const auto straight = sges_test::EmptyScratchDir("sges_cmaes_cli", "straight");
  ASSERT_EQ(Sges(RosenbrockRun("cmaes", "--budget 3000 --out " + dir.string())).status, 0);
  nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(dir / "config.json"));
  ASSERT_EQ(config["options"].erase("cmaes-max-cond"), 1u);
  std::ofstream(dir / "config.json") << config.dump(2) << "\n";
  nlohmann::json checkpoint = sges::ReadCheckpoint((dir / "checkpoint.ckpt").string());
  ASSERT_EQ(checkpoint["options"].erase("cmaes-max-cond"), 1u);
  sges::WriteCheckpoint((dir / "checkpoint.ckpt").string(), checkpoint);
  Outcome o = Sges("run --resume " + dir.string() + " --budget 6000");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("evaluations=6000"), std::string::npos) << o.output;
  ASSERT_EQ(Sges(RosenbrockRun("cmaes", "--budget 6000 --out " + straight.string())).status, 0);
  EXPECT_EQ(Rows(dir / "history.csv"), Rows(straight / "history.csv"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(straight);
}

TEST(CmaesCliErrors, BadOptionsExitTwoNamingTheField) {
  Outcome o = Sges("run --algo cmaes --cmaes-pop 1 --seed 1 --dim 5 --budget 100");
  EXPECT_EQ(o.status, 2);
  // The CLI's bound, not the library's hint "(or 0 for 4 + floor(3 ln n))": --cmaes-pop 0 means 2 * --pop.
  EXPECT_NE(o.output.find("--lambda: CmaesOptions: population = 1 must be >= 2 (or 0 for 2 * --pop)"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(o.output.find("floor(3 ln n)"), std::string::npos) << o.output;
  o = Sges("run --algo sep-cmaes --eigen-gap -3 --seed 1 --dim 5 --budget 100");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "sges: --eigen-gap: CmaesOptions: eigen_gap = -3 must be "));
  o = Sges("run --algo cmaes --cmaes-threads 0 --seed 1 --dim 5 --budget 100");
  EXPECT_TRUE(
      sges_test::ExitsTwoSaying(o, "sges: --cmaes-threads: CmaesOptions: threads = 0 must be in [1, 4096]"));
  for (const char* bad : {"-1", "0.5", "inf", "nan"}) {
    o = Sges(std::string("run --algo sep-cmaes --cmaes-max-cond ") + bad + " --seed 1 --dim 5 --budget 100");
    EXPECT_EQ(o.status, 2) << bad;
    EXPECT_NE(o.output.find(std::string("max_condition = ") + bad +
                            " must be a finite number >= 1 (or 0 for no stop)"),
              std::string::npos)
        << o.output;
  }
}

}  // namespace
