// End-to-end tests of `sges compare` on a tiny grid: outputs, determinism across --threads, refusals.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"
#include "dead_pid.h"
#include "scratch_dir.h"
#include "sges/history_csv.h"

namespace {

namespace fs = std::filesystem;

using sges_test::Outcome;
using sges_test::Sges;

fs::path TempDir(const std::string& name) { return sges_test::EmptyScratchDir("sges_compare_test", name); }

// The tiny grid: 2 functions x 2 algorithms x 2 seeds, 2 candidate learning rates, 20 iterations per run.
std::string TinyGrid(const fs::path& out, int threads, const std::string& funcs = "sphere,rastrigin") {
  return "compare --funcs " + funcs +
         " --algos es,sges --seeds 1..2 --lrs 0.5,0.1 --dim 20 --budget 2000 "
         "--k 5 --ks 2,5 --variance-repeats 4 --variance-every 5 --noise-table 65536 --threads " +
         std::to_string(threads) + " --out " + out.string();
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

// func/algo -> "median,min,max" of summary.csv.
std::map<std::string, std::string> SummaryLosses(const fs::path& dir) {
  std::map<std::string, std::string> losses;
  const auto rows = ReadCsv(dir / "summary.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() < 9) continue;
    losses[rows[i][0] + "/" + rows[i][1]] = rows[i][6] + "," + rows[i][7] + "," + rows[i][8];
  }
  return losses;
}

class CompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    one_ = new fs::path(TempDir("t1"));
    two_ = new fs::path(TempDir("t2"));
    first_ = new Outcome(Sges(TinyGrid(*one_, 1)));
    second_ = new Outcome(Sges(TinyGrid(*two_, 2)));
  }
  static void TearDownTestSuite() {
    fs::remove_all(one_->parent_path());
    delete one_;
    delete two_;
    delete first_;
    delete second_;
  }
  static fs::path* one_;
  static fs::path* two_;
  static Outcome* first_;
  static Outcome* second_;
};

fs::path* CompareTest::one_ = nullptr;
fs::path* CompareTest::two_ = nullptr;
Outcome* CompareTest::first_ = nullptr;
Outcome* CompareTest::second_ = nullptr;

TEST_F(CompareTest, WritesSummaryWithOneRowPerFunctionAndAlgorithm) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const auto rows = ReadCsv(*one_ / "summary.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].size(), 13u);
  EXPECT_EQ(rows[0][0], "func");
  EXPECT_EQ(rows[0][6], "median_final_loss");
  std::map<std::string, int> seen;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 13u) << i;
    ++seen[rows[i][0] + "/" + rows[i][1]];
    EXPECT_EQ(rows[i][4], "2");  // seeds
    const double median = std::stod(rows[i][6]), lo = std::stod(rows[i][7]), hi = std::stod(rows[i][8]);
    EXPECT_LE(lo, median);
    EXPECT_LE(median, hi);
    EXPECT_GT(std::stod(rows[i][2]), 0.0);                                  // chosen lr_ref
    EXPECT_DOUBLE_EQ(std::stod(rows[i][3]), std::stod(rows[i][2]) / 20.0);  // eta = eta_ref / n
  }
  for (const char* key : {"sphere/es", "sphere/sges", "rastrigin/es", "rastrigin/sges"})
    EXPECT_EQ(seen[key], 1);
}

TEST_F(CompareTest, RunHistoriesParseAndSpendTheBudget) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  for (const char* func : {"sphere", "rastrigin"}) {
    for (const char* algo : {"es", "sges"}) {
      for (int seed : {1, 2}) {
        const fs::path csv =
            *one_ / "runs" / func / (std::string(algo) + "-" + std::to_string(seed) + ".csv");
        const auto history = sges::ReadHistoryCsvFile(csv.string());
        ASSERT_EQ(history.size(), 21u) << csv;  // the start and 20 iterations of 100 evaluations
        EXPECT_EQ(history.back().evaluations, 2000);
      }
    }
  }
  // The variance-probe runs carry the variance column.
  const auto probe = sges::ReadHistoryCsvFile((*one_ / "runs/sphere/variance/sges-1.csv").string());
  int measured = 0;
  for (const auto& row : probe) measured += std::isfinite(row.variance) ? 1 : 0;
  EXPECT_EQ(measured, 4);  // iterations 0, 5, 10, 15
  EXPECT_TRUE(fs::exists(*one_ / "runs/sphere/k/sges-k2-2.csv"));
}

TEST_F(CompareTest, LrSelectionListsEveryCandidateAndMarksTheLowestLoss) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const auto rows = ReadCsv(*one_ / "lr_selection.csv");
  ASSERT_EQ(rows.size(), 9u);  // 2 functions x 2 algorithms x 2 candidates
  EXPECT_EQ(rows[0].size(), 8u);
  std::map<std::string, std::vector<std::pair<double, int>>> by_key;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 8u);
    EXPECT_EQ(rows[i][2], "1");  // chosen on the first seed
    by_key[rows[i][0] + "/" + rows[i][1]].push_back({std::stod(rows[i][5]), std::stoi(rows[i][7])});
  }
  ASSERT_EQ(by_key.size(), 4u);
  for (const auto& [key, candidates] : by_key) {
    ASSERT_EQ(candidates.size(), 2u) << key;
    EXPECT_EQ(candidates[0].second + candidates[1].second, 1) << key;
    const auto& chosen = candidates[0].second ? candidates[0] : candidates[1];
    const auto& other = candidates[0].second ? candidates[1] : candidates[0];
    EXPECT_LE(chosen.first, other.first) << key;
  }
}

TEST_F(CompareTest, ReportMentionsEveryFunctionAndTheMachine) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const std::string report = sges_test::ReadFile(*one_ / "report.md");
  for (const char* text : {"Sphere", "Rastrigin", "Vanilla ES", "SGES", "Running time", "Final loss",
                           "commit", "logical cores", "--funcs sphere,rastrigin", "figures/fig1_loss.png"}) {
    EXPECT_NE(report.find(text), std::string::npos) << text;
  }
}

TEST_F(CompareTest, FiguresAreDrawnWhenGnuplotIsInstalled) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  for (const char* name : {"fig1_loss", "fig2a_cosine", "fig2b_variance", "fig2c_k", "alpha"}) {
    EXPECT_TRUE(fs::exists(*one_ / "figures" / (std::string(name) + ".gp"))) << name;
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return;  // only the scripts without gnuplot
  for (const char* name : {"fig1_loss", "fig2a_cosine", "fig2b_variance", "fig2c_k", "alpha"}) {
    for (const char* ext : {".png", ".svg"}) {
      const fs::path image = *one_ / "figures" / (std::string(name) + ext);
      EXPECT_TRUE(fs::exists(image)) << image;
      if (fs::exists(image)) {
        EXPECT_GT(fs::file_size(image), 1000u) << image;
      }
    }
  }
}

TEST_F(CompareTest, ResultsDoNotDependOnThreads) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  ASSERT_EQ(second_->status, 0) << second_->output;
  const auto a = SummaryLosses(*one_), b = SummaryLosses(*two_);
  EXPECT_EQ(a.size(), 4u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(sges_test::ReadFile(*one_ / "lr_selection.csv"), sges_test::ReadFile(*two_ / "lr_selection.csv"));
}

// Off a terminal (a log, CI) the progress is one line per finished run; the runs announced at the start, the
// progress lines and the count in the closing line agree.
TEST_F(CompareTest, ProgressOffATerminalIsOneLinePerRun) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const std::string& out = first_->output;
  const std::string announce = "sges compare: ";
  const auto first = out.find(announce);
  ASSERT_NE(first, std::string::npos) << out;
  const int announced = std::stoi(out.substr(first + announce.size()));
  const auto last = out.rfind(announce);
  ASSERT_NE(last, first) << out;
  EXPECT_EQ(std::stoi(out.substr(last + announce.size())), announced) << out;
  int lines = 0;
  for (std::size_t at = out.find("done] elapsed"); at != std::string::npos;
       at = out.find("done] elapsed", at + 1))
    ++lines;
  EXPECT_GT(announced, 8);  // the 8 learning-rate trials and the second phase
  EXPECT_EQ(lines, announced) << out;
  EXPECT_NE(out.find("[" + std::to_string(announced) + "/" + std::to_string(announced) + " done]"),
            std::string::npos)
      << out;
}

TEST_F(CompareTest, RefusesAPreviousComparisonWithoutForce) {
  ASSERT_EQ(second_->status, 0) << second_->output;
  Outcome o = Sges(TinyGrid(*two_, 2));
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --out: '" + two_->string() + "' already holds a comparison (pass --force to replace it)\n"));
  EXPECT_TRUE(fs::exists(*two_ / "summary.csv"));  // untouched
  o = Sges(TinyGrid(*two_, 2, "sphere") + " --force");
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(ReadCsv(*two_ / "summary.csv").size(), 3u);
  EXPECT_FALSE(fs::exists(*two_ / "runs/rastrigin"));  // the previous comparison's runs are gone
}

TEST(Compare, UsageErrorsExitTwoNamingTheProblem) {
  const fs::path out = TempDir("bad");
  const std::string base =
      "compare --dim 20 --budget 200 --ks none --noise-table 65536 --out " + out.string();
  struct Case {
    std::string args;
    std::string expected;
  };
  for (const Case& c :
       std::vector<Case>{{" --algos es,nope,zzz --k 5", "nope, zzz"},
                         {" --funcs sphere,ackley --k 5", "ackley"},
                         {" --seeds 5..1 --k 5", "--seeds"},
                         {" --seeds 1,x --k 5", "--seeds"},
                         {" --lrs 0.5,-1 --k 5", "--lrs"},
                         {" --budget 1.5 --k 5", "--budget"},
                         // every run ended at iteration 0, and the report said nothing
                         {" --pop 101 --k 5",
                          "--budget: 200 is less than one iteration's 202 evaluations (2 x "
                          "--pop): every run would end before its first iteration"},
                         {" --threads -1 --k 5", "--threads"},
                         {" --variance-repeats 1 --k 5", "--variance-repeats"},
                         {" --bogus 3 --k 5", "--bogus"},
                         {" --k 50", "--k: GuidedOptions: subspace_dim = 50 must be < the dimension n = 20"},
                         // 2 * --pop overflowed into the library's lambda >= 2 check.
                         {" --algos cmaes --pop 1073741824 --k 5",
                          "--pop: CmaesOptions: population = 1073741824 must be <= 1073741823"}}) {
    const Outcome o = Sges(base + c.args);
    EXPECT_EQ(o.status, 2) << c.args << "\n" << o.output;
    EXPECT_NE(o.output.find(c.expected), std::string::npos) << c.args << "\n" << o.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;  // nothing written, not even an empty --out directory
  }
  const Outcome o = Sges("compare --dim 20");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "sges: --out: an output directory is required\n"));
  fs::remove_all(out.parent_path());
}

// The histories of every run under dir/runs, without their seconds column, by path.
std::map<std::string, std::string> RunHistories(const fs::path& dir) {
  std::map<std::string, std::string> runs;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "runs")) {
    if (entry.path().extension() != ".csv") continue;
    std::ifstream in(entry.path());
    std::string text;
    for (std::string line; std::getline(in, line);) text += line.substr(0, line.rfind(',')) + "\n";
    runs[fs::relative(entry.path(), dir).string()] = text;
  }
  return runs;
}

std::vector<fs::path> OutcomeFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "runs")) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 13 && name.substr(name.size() - 13) == ".outcome.json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// --resume keeps the runs whose outcome was saved and runs the others (missing, with an unreadable record, or
// with a history that lost rows or was changed) again; the comparison it completes equals one run in a single
// invocation.
TEST_F(CompareTest, ResumeKeepsTheSavedRunsAndRunsTheRest) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const fs::path dir = TempDir("resumed");
  ASSERT_EQ(Sges(TinyGrid(dir, 2)).status, 0);
  std::vector<fs::path> saved = OutcomeFiles(dir);
  ASSERT_GT(saved.size(), 8u);
  int kept = 0;
  for (std::size_t i = 0; i < saved.size(); ++i) {
    if (i % 2 == 0) {
      fs::remove(saved[i]);
      fs::remove(fs::path(saved[i]).replace_extension("").replace_extension(".csv"));
    } else if (i == 1) {
      fs::resize_file(saved[i], 7);  // a torn record: that run is done again
    } else if (i == 3 || i == 5) {
      // A history that lost its last row, or whose last row is another run's: that run is done again.
      const fs::path csv = fs::path(saved[i]).replace_extension("").replace_extension(".csv");
      std::string text = sges_test::ReadFile(csv);
      ASSERT_GT(text.size(), 2u);
      const std::size_t last = text.rfind('\n', text.size() - 2);
      text = i == 3 ? text.substr(0, last + 1)
                    : text.substr(0, last + 1) + text.substr(last + 1, text.find(',', last + 1) - last - 1) +
                          ",1,2,,,,,3\n";
      std::ofstream(csv, std::ios::trunc) << text;
    } else {
      ++kept;
    }
  }
  fs::remove(dir / "summary.csv");
  // What a comparison killed with SIGKILL leaves: its record still says it is running.
  std::string record = sges_test::ReadFile(dir / "compare.json");
  const auto at = record.find("\"complete\"");
  ASSERT_NE(at, std::string::npos) << record;
  record.replace(at, 10, "\"running\"");
  std::ofstream(dir / "compare.json") << record;
  // And the temporaries of the files it was writing: those of its outputs go, anything else stays.
  const std::string dead = std::to_string(sges_test::DeadPid()), live = std::to_string(::getpid());
  fs::create_directories(dir / "figures");
  const std::vector<fs::path> stale_temporaries = {
      dir / ("compare.json.tmp." + dead), dir / ("summary.csv.tmp." + dead),
      saved[1].parent_path() / ("history.csv.tmp." + dead), dir / "figures" / ("sphere.dat.tmp." + dead)};
  const std::vector<fs::path> kept_temporaries = {dir / ("compare.json.tmp." + live),
                                                  dir / ("notes.txt.tmp." + dead),
                                                  saved[1].parent_path() / ("history.csv.tmp." + live)};
  for (const auto& path : stale_temporaries) std::ofstream(path) << "x";
  for (const auto& path : kept_temporaries) std::ofstream(path) << "x";
  const Outcome o = Sges("compare --resume " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  for (const auto& path : stale_temporaries) EXPECT_FALSE(fs::exists(path)) << path;
  for (const auto& path : kept_temporaries) EXPECT_TRUE(fs::exists(path)) << path;
  EXPECT_NE(o.output.find("(" + std::to_string(kept) + " of them saved by an earlier invocation)"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(SummaryLosses(dir), SummaryLosses(*one_));
  EXPECT_EQ(sges_test::ReadFile(dir / "lr_selection.csv"), sges_test::ReadFile(*one_ / "lr_selection.csv"));
  EXPECT_EQ(RunHistories(dir), RunHistories(*one_));
  EXPECT_EQ(OutcomeFiles(dir).size(), saved.size());
  EXPECT_NE(sges_test::ReadFile(dir / "report.md")
                .find("resumed an interrupted comparison: " + std::to_string(kept) + " of"),
            std::string::npos);
}

// CMA-ES on Rosenbrock in dimension 10 (lambda 10) passes a condition number of 1e3 after about 430
// iterations (seed 1: 432), of the 1000 the budget allows.
std::string CmaesGrid(const fs::path& out, const std::string& more) {
  return "compare --funcs rosenbrock --algos cmaes --seeds 1..2 --dim 10 --budget 10000 --pop 5 --sigma 0.5 "
         "--ks none --variance-repeats 0 --threads 2 --out " +
         out.string() + " " + more;
}

TEST(Compare, CmaesMaxConditionStopsRunsAndTheReportSaysSo) {
  const fs::path dir = TempDir("max_cond");
  Outcome o = Sges(CmaesGrid(dir, "--cmaes-max-cond 1e3"));
  ASSERT_EQ(o.status, 0) << o.output;
  const std::vector<fs::path> saved = OutcomeFiles(dir);
  ASSERT_EQ(saved.size(), 2u);
  for (const auto& file : saved) {
    const std::string record = sges_test::ReadFile(file);
    EXPECT_NE(record.find("\"termination\": \"strategy_stopped\""), std::string::npos) << record;
    EXPECT_NE(record.find("> max_condition 1000 at iteration"), std::string::npos) << record;
  }
  const std::string report = sges_test::ReadFile(dir / "report.md");
  EXPECT_NE(report.find("(2 stopped)"), std::string::npos) << report;
  EXPECT_NE(report.find("CMA-ES stops a run once the condition number of C exceeds 1000"), std::string::npos);
  EXPECT_NE(sges_test::ReadFile(dir / "compare.json").find("\"cmaes-max-cond\": 1000.0"), std::string::npos);
  // Saved as finished: resumed as such (here: a complete comparison is left as it is).
  o = Sges("compare --resume " + dir.string());
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("already complete"), std::string::npos) << o.output;
  o = Sges(CmaesGrid(TempDir("max_cond_bad"), "--cmaes-max-cond -1"));
  EXPECT_TRUE(
      sges_test::ExitsTwoSaying(o, "max_condition = -1 must be a finite number >= 1 (or 0 for no stop)"));
  fs::remove_all(dir);
}

// A compare.json written before --cmaes-max-cond existed has no such key: its comparison resumes with the
// default, its saved runs kept.
TEST(Compare, ACompareJsonWithoutMaxConditionResumesWithTheDefault) {
  const fs::path dir = TempDir("old_record");
  ASSERT_EQ(Sges(CmaesGrid(dir, "")).status, 0);
  nlohmann::json record = nlohmann::json::parse(sges_test::ReadFile(dir / "compare.json"));
  ASSERT_EQ(record["options"]["cmaes-max-cond"], 1e14);
  record["options"].erase("cmaes-max-cond");
  record["status"] = "running";
  std::ofstream(dir / "compare.json", std::ios::trunc) << record.dump(2) << "\n";
  const Outcome o = Sges("compare --resume " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("(2 of them saved by an earlier invocation)"), std::string::npos) << o.output;
  fs::remove_all(dir);
}

TEST(Compare, ResumeRefusesOtherOptionsAndMissingComparisons) {
  const fs::path dir = TempDir("resume_refusals");
  Outcome o = Sges("compare --resume " + dir.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "holds nothing to resume"));
  ASSERT_EQ(Sges(TinyGrid(dir, 1, "sphere")).status, 0);
  o = Sges("compare --resume " + dir.string() + " --budget 4000");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --resume: the comparison in '" + dir.string() +
             "' was started with other options (budget differ); resume it with the options in " +
             (dir / "compare.json").string() + "\n"));
  o = Sges("compare --resume " + dir.string() + " --out " + dir.string());
  EXPECT_EQ(o.status, 2);
  const std::string report = sges_test::ReadFile(dir / "report.md");
  o = Sges("compare --resume " + dir.string() + " --threads 2");  // threads may change
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.output.find("already complete"), std::string::npos) << o.output;
  EXPECT_EQ(sges_test::ReadFile(dir / "report.md"), report);  // a complete comparison is left as it is
  // A torn compare.json is named as such.
  fs::resize_file(dir / "compare.json", 20);
  o = Sges("compare --resume " + dir.string());
  EXPECT_TRUE(
      sges_test::ExitsTwoSaying(o, "--resume: '" + dir.string() + "/compare.json' is not valid JSON ("));
}

// SIGTERM (or SIGINT) ends a comparison at its runs' next iteration: the finished runs stay saved, the exit
// status is 128 + the signal, and --resume completes it taking those runs up again.
TEST(Compare, InterruptedComparisonResumes) {
  const fs::path dir = TempDir("interrupted");
  // Twelve CMA-ES runs of about 0.2 s each, one at a time: the signal comes after the first.
  const pid_t pid = sges_test::SpawnSges(
      {"compare", "--funcs", "sphere", "--algos", "cmaes", "--seeds", "1..12", "--dim", "200", "--budget",
       "40000", "--ks", "none", "--variance-repeats", "0", "--threads", "1", "--out", dir.string()});
  for (int i = 0; i < 6000 && (!fs::exists(dir / "runs") || OutcomeFiles(dir).empty()); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(OutcomeFiles(dir).empty());
  const Outcome busy = Sges("compare --resume " + dir.string());  // while the first one still runs
  EXPECT_EQ(busy.status, 2);
  EXPECT_NE(busy.output.find("in use by another sges process"), std::string::npos) << busy.output;
  kill(pid, SIGTERM);
  EXPECT_EQ(sges_test::Wait(pid), 128 + SIGTERM);
  const std::size_t saved = OutcomeFiles(dir).size();
  EXPECT_LT(saved, 12u);  // it stopped before the end
  EXPECT_NE(sges_test::ReadFile(dir / "compare.json").find("\"interrupted\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  const Outcome o = Sges("compare --resume " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("(" + std::to_string(saved) + " of them saved"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("12 runs (0 learning-rate trials"), std::string::npos)
      << o.output;  // no CMA-ES trials
  EXPECT_EQ(OutcomeFiles(dir).size(), 12u);
  EXPECT_EQ(ReadCsv(dir / "summary.csv").size(), 2u);
}

}  // namespace
