// End-to-end: `sges run --algo cmaes|sep-cmaes`, its flags, its config file and its errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "scratch_dir.h"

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
  const auto dir = sges_test::ScratchDir("sges_cmaes_cli") / algo;
  std::filesystem::remove_all(dir);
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
  EXPECT_NE(text.find("\"cmaes-pop\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"eigen-gap\""), std::string::npos) << text;
  // The config re-runs the same history (with one thread for the products: the history is the same).
  const std::string again = (dir / "again.csv").string();
  o = Sges("run --config " + (dir / "run.config.json").string() + " --cmaes-threads 1 --out " + again);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(Rows(again), first);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BothVariants, CmaesCli, ::testing::Values("cmaes", "sep-cmaes"));

TEST(CmaesCliErrors, BadOptionsExitTwoNamingTheField) {
  Outcome o = Sges("run --algo cmaes --cmaes-pop 1 --seed 1 --dim 5 --budget 100");
  EXPECT_EQ(o.status, 2);
  // The CLI's bound, not the library's hint "(or 0 for 4 + floor(3 ln n))": --cmaes-pop 0 means 2 * --pop.
  EXPECT_NE(o.output.find("--cmaes-pop: 1 must be 0 (2 * --pop) or >= 2"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("floor(3 ln n)"), std::string::npos) << o.output;
  o = Sges("run --algo sep-cmaes --eigen-gap -3 --seed 1 --dim 5 --budget 100");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("eigen_gap = -3"), std::string::npos) << o.output;
  o = Sges("run --algo cmaes --cmaes-threads 0 --seed 1 --dim 5 --budget 100");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("threads = 0"), std::string::npos) << o.output;
}

}  // namespace
