// A check that two trainings gave the same rows, for the tests that run one training two ways.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sges/rl/trainer.h"

namespace sges::rl::testing {

/// Expects a and b to hold the same rows to the bit: timesteps, unstable episodes, training return, the
/// evaluation and alpha (NaN, which strategies without one report, equals NaN); label names the case.
inline void ExpectSameRows(const std::vector<TrainRecord>& a, const std::vector<TrainRecord>& b,
                           const std::string& label = "") {
  EXPECT_EQ(a.size(), b.size()) << label;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a[i].timesteps, b[i].timesteps) << label << " row " << i;
    EXPECT_EQ(a[i].unstable_episodes, b[i].unstable_episodes) << label << " row " << i;
    EXPECT_EQ(a[i].train_return_mean, b[i].train_return_mean) << label << " row " << i;
    EXPECT_EQ(a[i].eval.episodes, b[i].eval.episodes) << label << " row " << i;
    if (a[i].eval.episodes > 0) {
      EXPECT_EQ(a[i].eval.mean, b[i].eval.mean) << label << " row " << i;
    }
    EXPECT_TRUE(a[i].alpha == b[i].alpha || (std::isnan(a[i].alpha) && std::isnan(b[i].alpha)))
        << label << " row " << i << ": alpha " << a[i].alpha << " vs " << b[i].alpha;
  }
}

}  // namespace sges::rl::testing
