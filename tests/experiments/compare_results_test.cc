// The learning-rate choice and the summary of a comparison's runs.
#include "sges/experiments/compare_results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace sges::experiments {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Median, OfOddEvenEmptyAndInfiniteValues) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_EQ(Median({1.0, kInf}), kInf);  // no inf - inf
}

RunRecord Trial(const std::string& algo, double lr, double loss) {
  RunRecord r;
  r.spec = {RunKind::kLrTrial, "sphere", algo, 1, lr, 5, false};
  r.outcome.termination = std::isfinite(loss) ? Termination::kBudgetExhausted : Termination::kNonFiniteValue;
  r.outcome.final_loss = loss;
  return r;
}

TEST(ChooseLearningRates, TakesTheLowestLossTheEarlierOnATieAndTheSmallestIfAllDiverge) {
  CompareSettings s;
  s.funcs = {"sphere"};
  s.algos = {"es", "sges", "asebo", "cmaes"};
  s.seeds = {1};
  s.lr_refs = {0.5, 0.1, 0.01};
  const std::vector<RunRecord> runs = {
      Trial("es", 0.5, 3.0),     Trial("es", 0.1, 1.0),     Trial("es", 0.01, 2.0),
      Trial("sges", 0.5, 1.0),   Trial("sges", 0.1, 1.0),   Trial("sges", 0.01, 2.0),
      Trial("asebo", 0.5, kInf), Trial("asebo", 0.1, kInf), Trial("asebo", 0.01, kInf)};
  const auto choices = ChooseLearningRates(s, runs);
  ASSERT_EQ(choices.size(), 3u);  // CMA-ES has no learning rate
  EXPECT_EQ(choices[0].chosen, 0.1);
  EXPECT_EQ(choices[1].chosen, 0.5);
  EXPECT_FALSE(choices[1].all_diverged);
  EXPECT_EQ(choices[2].chosen, 0.01);
  EXPECT_TRUE(choices[2].all_diverged);
  EXPECT_EQ(choices[2].candidates.size(), 3u);
}

TEST(Summarize, CountsTheGridRunsOfEachFunctionAndAlgorithm) {
  Comparison c;
  c.settings.funcs = {"sphere"};
  c.settings.algos = {"es"};
  c.settings.seeds = {1, 2, 3};
  c.settings.dim = 10;
  c.lr_choices = {{"sphere", "es", 1, 0.5, false, {}}};
  for (std::uint64_t seed : {1, 2, 3}) {
    RunRecord r;
    r.spec = {RunKind::kGrid, "sphere", "es", seed, 0.5, 5, false};
    r.outcome.termination = seed == 3 ? Termination::kNonFiniteValue : Termination::kBudgetExhausted;
    r.outcome.final_loss = seed == 3 ? kInf : static_cast<double>(seed);
    r.outcome.seconds = 2.0 * static_cast<double>(seed);
    c.runs.push_back(r);
  }
  const auto rows = Summarize(c);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].runs, 3);
  EXPECT_EQ(rows[0].diverged, 1);
  EXPECT_EQ(rows[0].median_loss, 2.0);
  EXPECT_EQ(rows[0].max_loss, kInf);
  EXPECT_EQ(*rows[0].lr, 0.05);
  EXPECT_EQ(rows[0].mean_seconds, 4.0);
}

}  // namespace
}  // namespace sges::experiments
