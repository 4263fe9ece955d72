#include "sges/session/recorded_options.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace sges {
namespace {

using Keys = std::vector<std::string>;

TEST(DifferingKeys, NamesTheKeysWhoseValuesDifferOrThatOneSideLacks) {
  const nlohmann::json recorded = {{"budget", 100}, {"dim", 10}, {"sigma", 0.1}, {"threads", 2}};
  EXPECT_EQ(DifferingKeys(recorded, recorded), Keys{});
  nlohmann::json now = recorded;
  now["budget"] = 200;
  now["threads"] = 4;
  EXPECT_EQ(DifferingKeys(recorded, now), (Keys{"budget", "threads"}));
  EXPECT_EQ(DifferingKeys(recorded, now, {"threads"}), Keys{"budget"});
  // A key now lacks and one only now has both differ: now's keys first, then those only recorded has.
  now.erase("sigma");
  now["pop"] = 5;
  EXPECT_EQ(DifferingKeys(recorded, now, {"threads"}), (Keys{"budget", "pop", "sigma"}));
  now.erase("threads");
  EXPECT_EQ(DifferingKeys(recorded, now, {"threads"}), (Keys{"budget", "pop", "sigma"}));
}

// SameRun, unlike DifferingKeys, lets either side lack a key: a key recorded lacks was added since.
TEST(SameRun, IgnoresKeysEitherSideLacks) {
  const nlohmann::json recorded = {{"budget", 100}, {"old", 1}};
  EXPECT_TRUE(SameRun(recorded, {{"budget", 100}, {"new", 2}}));
  EXPECT_FALSE(SameRun(recorded, {{"budget", 200}}));
  EXPECT_FALSE(DifferingKeys(recorded, {{"budget", 100}, {"new", 2}}).empty());
}

}  // namespace
}  // namespace sges
