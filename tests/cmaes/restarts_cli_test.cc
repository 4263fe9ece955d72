// End-to-end: `sges run --algo cmaes --restarts ipop|bipop`: the runs in restarts.csv, the history as
// without restarts, a resumed run equal to an uninterrupted one, and the refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using sges_test::Outcome;
using sges_test::ReadFile;
using sges_test::Sges;

fs::path Dir(const std::string& name) { return sges_test::EmptyScratchDir("sges_restarts_cli", name); }

// The lines of a file, without the seconds column if it is history.csv's.
std::vector<std::string> Lines(const fs::path& file, bool drop_seconds = false) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(drop_seconds ? line.substr(0, line.rfind(',')) : line);
  }
  return lines;
}

// The fields of a restarts.csv line (the quoted stop last, unsplit).
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line.substr(0, line.find(",\"")));
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  fields.push_back(line.substr(line.find(",\"") + 1));
  return fields;
}

// Rastrigin in dimension 5 from the literature's sigma0 = 2, with CMA-ES's default lambda = 8.
std::string RastriginRun(const std::string& more) {
  return "run --algo cmaes --func rastrigin --dim 5 --lambda 8 --sigma 2 --seed 3 --budget 40000 " + more;
}

TEST(RestartsCli, IpopRecordsItsRunsBesideAnUnchangedHistory) {
  const fs::path dir = Dir("ipop");
  Outcome o = Sges(RastriginRun("--restarts ipop --out " + dir.string()));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("sges run: ipop-cmaes: "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(" runs, populations 8,16,32,"), std::string::npos) << o.output;
  const std::vector<std::string> runs = Lines(dir / "restarts.csv");
  ASSERT_GE(runs.size(), 5u);  // the header and at least 4 runs
  EXPECT_EQ(runs[0],
            "restart,regime,population,sigma0,first_iteration,iterations,evaluations,max_evaluations,stop");
  const std::vector<std::string> history = Lines(dir / "history.csv");
  EXPECT_EQ(history[0], "iteration,evaluations,loss,alpha,subspace_fraction,cosine,variance,seconds");
  // The runs' evaluations add up to the history's last row; each run starts at the row the one before ended.
  long long evaluations = 0, first = 0;
  int population = 4;
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const std::vector<std::string> f = Fields(runs[r]);
    ASSERT_EQ(f.size(), 9u) << runs[r];
    EXPECT_EQ(f[0], std::to_string(r - 1));
    EXPECT_EQ(f[1], r == 1 ? "first" : "large");
    EXPECT_EQ(std::stoi(f[2]), 2 * population) << runs[r];
    population = std::stoi(f[2]);
    EXPECT_EQ(std::stoll(f[4]), first);
    first += std::stoll(f[5]);
    evaluations += std::stoll(f[6]);
    EXPECT_EQ(f[8] == "\"\"", r + 1 == runs.size()) << runs[r];
  }
  EXPECT_EQ(history.size(), static_cast<std::size_t>(first) + 2);  // the header, row 0 and one per iteration
  EXPECT_EQ(Fields(history.back())[1], std::to_string(evaluations));
  EXPECT_NE(ReadFile(dir / "config.json").find("\"restarts\": \"ipop\""), std::string::npos);
  // The same run again over it without restarts leaves no restarts.csv.
  o = Sges(RastriginRun("--out " + dir.string() + " --force"));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_FALSE(fs::exists(dir / "restarts.csv"));
  EXPECT_EQ(o.output.find("populations"), std::string::npos) << o.output;
}

// A run stopped after restarts and resumed equals the uninterrupted run: history, restarts and all.
TEST(RestartsCli, ResumedAfterRestartsEqualsTheUninterruptedRun) {
  for (const char* kind : {"ipop", "bipop"}) {
    SCOPED_TRACE(kind);
    const fs::path whole = Dir(std::string("whole-") + kind), stopped = Dir(std::string("stopped-") + kind);
    const std::string restarts = std::string("--restarts ") + kind + " --checkpoint-every 50 ";
    ASSERT_EQ(Sges(RastriginRun(restarts + "--out " + whole.string())).status, 0);
    const std::vector<std::string> runs = Lines(whole / "restarts.csv");
    ASSERT_GE(runs.size(), 4u);
    // Stopped a few iterations into its third run.
    const long long third = std::stoll(Fields(runs[3])[4]);
    Outcome o = Sges(RastriginRun(restarts + "--max-iterations " + std::to_string(third + 5) + " --out " +
                                  stopped.string()));
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_EQ(Lines(stopped / "restarts.csv").size(), 4u);
    o = Sges("run --resume " + stopped.string() + " --max-iterations 0");
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_EQ(Lines(stopped / "history.csv", true), Lines(whole / "history.csv", true));
    EXPECT_EQ(Lines(stopped / "restarts.csv"), runs);
  }
}

// sges compare takes ipop-cmaes and bipop-cmaes as algorithms: each run is `sges run --algo cmaes
// --restarts`.
TEST(RestartsCli, CompareRunsIpopAndBipopAsSgesRunDoes) {
  const fs::path dir = Dir("compare"), run = Dir("compare-run");
  Outcome o = Sges(
      "compare --funcs rastrigin --algos cmaes,ipop-cmaes,bipop-cmaes --seeds 1..1 --dim 5 --budget 20000 "
      "--pop 4 --sigma 2 --ks none --variance-repeats 0 --threads 2 --out " +
      dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  const std::string summary = ReadFile(dir / "summary.csv");
  EXPECT_NE(summary.find("\nrastrigin,ipop-cmaes,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nrastrigin,bipop-cmaes,"), std::string::npos) << summary;
  EXPECT_NE(ReadFile(dir / "report.md").find("IPOP-CMA-ES"), std::string::npos);
  for (const char* kind : {"ipop", "bipop"}) {
    o = Sges("run --algo cmaes --restarts " + std::string(kind) +
             " --func rastrigin --dim 5 --budget 20000 --pop 4 --sigma 2 --seed 1 --out " + run.string() +
             " --force");
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_EQ(Lines(dir / "runs" / "rastrigin" / (std::string(kind) + "-cmaes-1.csv"), true),
              Lines(run / "history.csv", true))
        << kind;
  }
  EXPECT_NE(Lines(dir / "runs" / "rastrigin" / "cmaes-1.csv", true), Lines(run / "history.csv", true));
  o = Sges("compare --funcs rastrigin --algos ipop --dim 5 --out " + Dir("compare-bad").string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--algos: not in the registry: ipop ("));
}

TEST(RestartsCli, BadRestartOptionsExitTwoNamingTheFlag) {
  Outcome o = Sges("run --algo cmaes --restarts sometimes --dim 3 --budget 100 --seed 1");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--restarts"));
  o = Sges("run --algo cmaes --restarts ipop --restart-factor 1 --dim 3 --budget 100 --seed 1");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "--restart-factor: RestartOptions: increase_factor = 1 must be a finite number > 1"));
  o = Sges("run --algo sep-cmaes --max-restarts 3 --dim 3 --budget 100 --seed 1");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o,
      "--max-restarts: CmaesOptions: restart.max_restarts = 3 has no effect with restarts = "
      "none"));
}

}  // namespace
