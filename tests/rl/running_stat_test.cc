#include "sges/rl/running_stat.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "edited_state.h"
#include "sges/problems/functions.h"

namespace sges::rl {
namespace {

TEST(RunningStat, MergeMatchesOneStatThatSawEverything) {
  // Chan's merge is exact in real arithmetic; in doubles it may differ from sequential Welford by
  // rounding only: 1e-12 relative is a thousand times the expected error for 300 well-scaled vectors.
  const int n = 5;
  RunningStat all(n), merged(n);
  std::vector<RunningStat> parts;
  int seed = 0;
  for (int part : {1, 7, 0, 100, 192}) {
    RunningStat s(n);
    for (int i = 0; i < part; ++i) {
      const Eigen::VectorXd x = 3.0 * InitialPoint(seed++, n) + Eigen::VectorXd::Constant(n, 10.0);
      s.Push(x);
      all.Push(x);
    }
    merged.Merge(s);
  }
  ASSERT_EQ(merged.count(), all.count());
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(merged.mean()[i], all.mean()[i], 1e-12 * std::abs(all.mean()[i]));
    EXPECT_NEAR(merged.Variance()[i], all.Variance()[i], 1e-12 * all.Variance()[i]);
  }
}

TEST(RunningStat, MomentsAreTheSampleMoments) {
  RunningStat s(1);
  for (double v : {1.0, 2.0, 4.0}) s.Push(Eigen::VectorXd::Constant(1, v));
  EXPECT_DOUBLE_EQ(s.mean()[0], 7.0 / 3.0);
  EXPECT_NEAR(
      s.Variance()[0],
      ((1 - 7.0 / 3) * (1 - 7.0 / 3) + (2 - 7.0 / 3) * (2 - 7.0 / 3) + (4 - 7.0 / 3) * (4 - 7.0 / 3)) / 2.0,
      1e-14);
  RunningStat one(1);
  one.Push(Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_DOUBLE_EQ(one.Variance()[0], 9.0);  // ARS's convention for a single sample
  EXPECT_DOUBLE_EQ(RunningStat(1).Variance()[0], 0.0);
}

TEST(RunningStat, SaveLoadIsExactAndChecksTheSize) {
  RunningStat s(3), t(3);
  for (int i = 0; i < 10; ++i) s.Push(InitialPoint(i, 3));
  nlohmann::json state;
  s.SaveState(&state);
  t.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_EQ(s.mean(), t.mean());
  EXPECT_EQ(s.Variance(), t.Variance());
  RunningStat wrong(4);
  EXPECT_THROW(wrong.LoadState(state), std::invalid_argument);
  EXPECT_THROW(wrong.Merge(s), std::invalid_argument);
}

TEST(RunningStat, LoadStateRefusesANegativeCountOrM2) {
  RunningStat s(3), t(3);
  for (int i = 0; i < 10; ++i) s.Push(InitialPoint(i, 3));
  t.Push(InitialPoint(20, 3));
  nlohmann::json saved;
  s.SaveState(&saved);
  sges::testing::ExpectRefusedAndKept(t, sges::testing::Edited(saved, "/count", -1),
                                      "RunningStat: saved count = -1 must be >= 0");
  sges::testing::ExpectRefusedAndKept(t, sges::testing::Edited(saved, "/m2/2", -1e-3),
                                      "RunningStat: saved m2[2] = -0.001 must be >= 0");
  t.LoadState(sges::testing::Edited(saved, "/m2/2", std::numeric_limits<double>::quiet_NaN()));  // NaN inputs
  EXPECT_TRUE(std::isnan(t.m2()[2]));
}

}  // namespace
}  // namespace sges::rl
