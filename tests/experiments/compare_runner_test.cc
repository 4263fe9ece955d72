// Running a comparison's runs with a strategy maker of the caller's, and saving them for a resume.
#include "sges/experiments/compare_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scratch_dir.h"
#include "sges/es/factories.h"
#include "sges/experiments/curves.h"
#include "sges/experiments/machine_info.h"
#include "sges/experiments/progress_meter.h"

namespace sges::experiments {
namespace {

CompareSettings Tiny() {
  CompareSettings s;
  s.funcs = {"sphere"};
  s.algos = {"es"};
  s.seeds = {1, 2};
  s.lr_refs = {0.5};
  s.budget = 1000;
  s.dim = 10;
  s.pop = 10;
  s.noise_table = 1 << 16;
  return s;
}

// Vanilla ES straight from the core library (no command-line registry).
std::unique_ptr<Strategy> MakeEs(const CompareSettings& s, const RunSpec& spec, Eigen::VectorXd x0,
                                 std::shared_ptr<const NoiseTable> table) {
  VanillaEsOptions o;
  o.es.seed = spec.seed;
  o.es.num_directions = s.pop;
  o.es.sigma = 0.01;
  o.es.noise_table_size = s.noise_table;
  o.step.learning_rate = spec.lr_ref / s.dim;
  return MakeVanillaEs(std::move(x0), o, std::move(table));
}

TEST(RunOne, RunsTheMakersStrategyWithinTheBudgetAndRepeatsItself) {
  const CompareSettings s = Tiny();
  const RunSpec spec{RunKind::kGrid, "sphere", "es", 1, 0.5, 5, false};
  const auto table = NoiseTable::Shared(1, s.noise_table);
  const RunOutcome a = RunOne(s, spec, MakeEs, table);
  const RunOutcome b = RunOne(s, spec, MakeEs, table);
  EXPECT_EQ(a.termination, Termination::kBudgetExhausted);
  EXPECT_EQ(a.evaluations, 1000);
  EXPECT_EQ(a.iterations, 50);
  ASSERT_EQ(a.history.size(), 51u);
  EXPECT_LT(a.final_loss, a.history.front().loss);
  EXPECT_EQ(a.final_loss, b.final_loss);
  EXPECT_FALSE(a.diverged());
}

TEST(SaveOutcome, IsReadBackAndAChangedHistoryIsNot) {
  const std::string dir = (sges_test::ScratchDir("compare_runner_test") / "save").string();
  const CompareSettings s = Tiny();
  const RunSpec spec{RunKind::kGrid, "sphere", "es", 2, 0.5, 5, false};
  const RunOutcome run = RunOne(s, spec, MakeEs, NoiseTable::Shared(2, s.noise_table));
  std::filesystem::create_directories(std::filesystem::path(dir) / "runs/sphere");
  SaveOutcome(dir, spec, run);
  const auto loaded = LoadOutcome(dir, spec);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->final_loss, run.final_loss);
  EXPECT_EQ(loaded->iterations, run.iterations);
  ASSERT_EQ(loaded->history.size(), run.history.size());
  EXPECT_TRUE(loaded->history.back().SameAs(run.history.back()));

  RunSpec other = spec;
  other.lr_ref = 0.1;  // same CSV path, another run
  EXPECT_FALSE(LoadOutcome(dir, other).has_value());

  std::ofstream((std::filesystem::path(dir) / spec.CsvPath()).string(), std::ios::trunc)
      << "iteration,evaluations,loss,alpha,subspace_fraction,cosine,variance,seconds\n0,0,1,,,,,0\n";
  EXPECT_FALSE(LoadOutcome(dir, spec).has_value());  // rows lost: done again
}

TEST(RunAll, GivesTheOutcomesInTheOrderOfTheSpecsWhateverTheWorkers) {
  const CompareSettings s = Tiny();
  const std::vector<RunSpec> specs = {{RunKind::kGrid, "sphere", "es", 1, 0.5, 5, false},
                                      {RunKind::kGrid, "sphere", "es", 2, 0.5, 5, false}};
  const std::map<std::uint64_t, std::shared_ptr<const NoiseTable>> tables = {
      {1, NoiseTable::Shared(1, s.noise_table)}, {2, NoiseTable::Shared(2, s.noise_table)}};
  std::vector<double> losses[2];
  for (int threads : {1, 2}) {
    const std::string dir =
        (sges_test::ScratchDir("compare_runner_test") / ("all" + std::to_string(threads))).string();
    ThreadPool pool(threads);
    int reused = -1;
    for (const auto& o : RunAll(s, specs, MakeEs, tables, dir, 0, &pool, nullptr, {}, &reused))
      losses[threads - 1].push_back(o.final_loss);
    EXPECT_EQ(reused, 0);
    EXPECT_TRUE(LoadOutcome(dir, specs[1]).has_value());
  }
  EXPECT_EQ(losses[0], losses[1]);
  EXPECT_NE(losses[0][0], losses[0][1]);
}

TEST(MedianBand, ResamplesEachRunOntoTheGrid) {
  std::vector<IterationRecord> a(3), b(2);
  for (int i = 0; i < 3; ++i) a[i] = {i, 10 * i, 10.0 - i};
  for (int i = 0; i < 2; ++i) b[i] = {i, 10 * i, 20.0 - i};
  const auto band = MedianBand(
      {&a, &b}, [](const IterationRecord& r) { return r.loss; }, LinearGrid(0, 20, 3), Resample::kLast);
  ASSERT_EQ(band.size(), 3u);
  EXPECT_EQ(band[2].x, 20.0);
  EXPECT_EQ(band[2].min, 8.0);   // a's last row
  EXPECT_EQ(band[2].max, 19.0);  // b ended at 10 evaluations: its last value carries on
  EXPECT_EQ(band[2].median, 13.5);
  EXPECT_EQ(band[2].count, 2);
}

TEST(MachineInfo, QuotesForTheShellAndFormatsDurations) {
  EXPECT_EQ(ShellQuote("runs/a-1.csv"), "runs/a-1.csv");
  EXPECT_EQ(ShellQuote("it's here"), "'it'\\''s here'");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(FormatDuration(42), "42s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
}

}  // namespace
}  // namespace sges::experiments
