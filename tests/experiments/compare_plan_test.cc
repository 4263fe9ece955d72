// The comparison's settings texts and its list of runs.
#include "sges/experiments/compare_plan.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace sges::experiments {
namespace {

// Returns the message of the SettingsError that f throws ("" if it throws none).
template <typename F>
std::string Refusal(F f) {
  try {
    f();
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseSeedList, TakesRangesAndSingleSeeds) {
  EXPECT_EQ(ParseSeedList("--seeds", "1..3,7"), (std::vector<std::uint64_t>{1, 2, 3, 7}));
  EXPECT_EQ(ParseSeedList("--seeds", "18446744073709551615"),
            (std::vector<std::uint64_t>{18446744073709551615ull}));
}

TEST(ParseSeedList, RefusesBadTextNamingTheFlag) {
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "3..1"); }), "--seeds: empty range '3..1'");
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "1,2..3"); }), "");
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "1,1..2"); }), "--seeds: duplicate item in '1,1..2'");
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "-1"); }), "--seeds: '-1' is not a non-negative integer");
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "1,"); }), "--seeds: empty item in '1,'");
  EXPECT_EQ(Refusal([] { ParseSeedList("--seeds", "0..10000"); }),
            "--seeds: range '0..10000' has more than 10000 seeds");
}

TEST(ParseNameList, RoundTripsThroughJoinNames) {
  const auto names = ParseNameList("--funcs", "sphere,rastrigin");
  EXPECT_EQ(names, (std::vector<std::string>{"sphere", "rastrigin"}));
  EXPECT_EQ(JoinNames(names), "sphere,rastrigin");
  EXPECT_EQ(Refusal([] { ParseNameList("--funcs", "a,,b"); }), "--funcs: empty item in 'a,,b'");
}

TEST(ParsePositiveList, RefusesZeroNegativeAndText) {
  EXPECT_EQ(ParsePositiveList("--lrs", "0.5,1e-3"), (std::vector<double>{0.5, 1e-3}));
  EXPECT_EQ(Refusal([] { ParsePositiveList("--lrs", "0"); }), "--lrs: '0' is not a positive number");
  EXPECT_EQ(Refusal([] { ParsePositiveList("--lrs", "x"); }), "--lrs: 'x' is not a positive number");
  EXPECT_EQ(Refusal([] { ParsePositiveIntList("--ks", "2,0"); }), "--ks: '0' is not a positive integer");
}

CompareSettings Tiny() {
  CompareSettings s;
  s.funcs = {"sphere", "rastrigin"};
  s.algos = {"es", "sges", "cmaes"};
  s.seeds = {1, 2, 3};
  s.lr_refs = {0.5, 0.1};
  s.k = 5;
  s.ks = {2, 5};
  return s;
}

TEST(FirstPhaseRuns, HandsOutTheCmaesGridFirstThenTheTrialsOnTheFirstSeed) {
  const auto runs = FirstPhaseRuns(Tiny());
  ASSERT_EQ(runs.size(), 2u * 3 + 2u * 2 * 2);  // CMA-ES x funcs x seeds, then funcs x ES algos x lrs
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(runs[i].kind, RunKind::kGrid);
    EXPECT_EQ(runs[i].algo, "cmaes");
  }
  for (std::size_t i = 6; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].kind, RunKind::kLrTrial);
    EXPECT_EQ(runs[i].seed, 1u);
  }
  EXPECT_EQ(runs[6].CsvPath(), "runs/sphere/lr-trials/es-lr0.5-1.csv");
}

TEST(SecondPhaseRuns, AddsTheOtherSeedsTheVarianceProbesAndTheOtherKs) {
  const auto runs = SecondPhaseRuns(
      Tiny(), [](const std::string&, const std::string& algo) { return algo == "es" ? 0.5 : 0.1; });
  int grid = 0, variance = 0, subspace = 0;
  for (const auto& r : runs) {
    grid += r.kind == RunKind::kGrid;
    variance += r.kind == RunKind::kVariance;
    subspace += r.kind == RunKind::kSubspace;
    EXPECT_EQ(r.lr_ref, r.algo == "es" ? 0.5 : 0.1) << r.Label();
  }
  EXPECT_EQ(grid, 2 * 2 * 2);  // funcs x ES algos x the seeds after the first
  EXPECT_EQ(variance, 2 * 3);  // es and sges on Sphere, every seed
  EXPECT_EQ(subspace, 1 * 3);  // k = 2 (k = 5 is the grid's own), every seed
  const RunSpec k_run{RunKind::kSubspace, "sphere", "sges", 2, 0.1, 2, false};
  EXPECT_EQ(k_run.CsvPath(), "runs/sphere/k/sges-k2-2.csv");
  EXPECT_EQ(k_run.Label(), "sphere sges seed 2 lr 0.1 (k 2)");
}

TEST(HasLearningRate, IsFalseForTheCmaesFamilyOnly) {
  EXPECT_TRUE(HasLearningRate("sges"));
  EXPECT_FALSE(HasLearningRate("cmaes"));
  EXPECT_FALSE(HasLearningRate("sep-cmaes"));
  EXPECT_EQ(AlgoTitle("es"), "Vanilla ES");
  EXPECT_EQ(FuncTitle("rastrigin"), "Rastrigin");
}

// Each algorithm of the comparison has its paper name and a colour of its own; another keeps its name.
TEST(AlgoTitle, NamesAndColoursEveryAlgorithmApart) {
  std::set<std::string> titles, colors;
  for (const char* algo : {"es", "ges", "sges", "asebo", "cmaes", "sep-cmaes", "ipop-cmaes", "bipop-cmaes"}) {
    titles.insert(AlgoTitle(algo));
    colors.insert(AlgoColor(algo));
  }
  EXPECT_EQ(titles.size(), 8u);
  EXPECT_EQ(colors.size(), 8u);
  EXPECT_EQ(AlgoTitle("sep-cmaes"), "sep-CMA-ES");
  EXPECT_EQ(AlgoColor("sges"), "#d62728");
  EXPECT_EQ(AlgoTitle("other"), "other");
  EXPECT_EQ(colors.count(AlgoColor("other")), 0u);
}

}  // namespace
}  // namespace sges::experiments
