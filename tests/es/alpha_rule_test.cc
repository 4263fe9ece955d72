#include "sges/es/alpha_rule.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "refusal.h"

namespace sges {
namespace {

TEST(AlphaRule, GrowsWhenSubspaceSamplesWin) {
  AlphaRuleOptions o;  // delta 1.005, clamps [0.3, 0.7]
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, 1.0, 2.0, o), 0.5 * 1.005);
}

TEST(AlphaRule, ShrinksWhenSubspaceSamplesLoseOrTie) {
  AlphaRuleOptions o;
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, 2.0, 1.0, o), 0.5 / 1.005);
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, 1.0, 1.0, o), 0.5 / 1.005);  // r_G >= r_perp decreases
}

TEST(AlphaRule, EmptySubspaceGroupRaisesAlpha) {
  AlphaRuleOptions o;
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, std::nullopt, 3.0, o), 0.5 * 1.005);
}

TEST(AlphaRule, EmptyOtherGroupLowersAlpha) {
  AlphaRuleOptions o;
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, 3.0, std::nullopt, o), 0.5 / 1.005);
}

TEST(AlphaRule, BothGroupsEmptyLeavesAlpha) {
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.42, std::nullopt, std::nullopt, AlphaRuleOptions{}), 0.42);
}

TEST(AlphaRule, ClampsAtBothBounds) {
  AlphaRuleOptions o;
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.699, 0.0, 1.0, o), 0.7);
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.7, 0.0, 1.0, o), 0.7);
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.301, 1.0, 0.0, o), 0.3);
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.3, 1.0, 0.0, o), 0.3);
}

TEST(AlphaRule, RlConstants) {
  AlphaRuleOptions o{0.5, 1.05, 0.8, 0.1, true};
  double a = 0.5;
  for (int i = 0; i < 100; ++i) a = UpdateAlpha(a, 0.0, 1.0, o);
  EXPECT_DOUBLE_EQ(a, 0.8);
  for (int i = 0; i < 100; ++i) a = UpdateAlpha(a, 1.0, 0.0, o);
  EXPECT_DOUBLE_EQ(a, 0.1);
}

TEST(AlphaRule, FixedAlphaNeverMoves) {
  AlphaRuleOptions o;
  o.adaptive = false;
  EXPECT_DOUBLE_EQ(UpdateAlpha(0.5, 0.0, 1.0, o), 0.5);
}

// The authors' RL code: an empty group, or a group whose mean is exactly 0 (their marker of a missing
// group), leaves alpha as it is; two non-empty groups update it as kFavour does.
TEST(AlphaRule, SkipLeavesAlphaWhenAGroupIsEmptyOrItsMeanIsZero) {
  AlphaRuleOptions o;
  o.empty_group = EmptyGroup::kSkip;
  EXPECT_EQ(UpdateAlpha(0.5, std::nullopt, 3.0, o), 0.5);
  EXPECT_EQ(UpdateAlpha(0.5, 3.0, std::nullopt, o), 0.5);
  EXPECT_EQ(UpdateAlpha(0.5, 0.0, 3.0, o), 0.5);
  EXPECT_EQ(UpdateAlpha(0.5, 3.0, 0.0, o), 0.5);
  EXPECT_EQ(UpdateAlpha(0.5, 1.0, 2.0, o), 0.5 * 1.005);
  EXPECT_EQ(UpdateAlpha(0.5, 2.0, 1.0, o), 0.5 / 1.005);
  // kFavour moves alpha in all four of the first cases.
  o.empty_group = EmptyGroup::kFavour;
  EXPECT_EQ(UpdateAlpha(0.5, 0.0, 3.0, o), 0.5 * 1.005);
  EXPECT_EQ(UpdateAlpha(0.5, 3.0, 0.0, o), 0.5 / 1.005);
}

TEST(AlphaRule, EmptyGroupNamesRoundTripAndOthersAreRefused) {
  for (EmptyGroup g : {EmptyGroup::kFavour, EmptyGroup::kSkip})
    EXPECT_EQ(EmptyGroupFromString(ToString(g)), g);
  EXPECT_EQ(ToString(EmptyGroup::kSkip), "skip");
  EXPECT_THROW(EmptyGroupFromString("ignore"), std::invalid_argument);
  AlphaRuleOptions o;
  o.empty_group = static_cast<EmptyGroup>(5);
  Refusal why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(
      sges_test::IsRefusal(why, "empty_group", "5", "is not an EmptyGroup (favour or skip)", "empty-group"));
}

TEST(AlphaRule, OnProgressRisesOnImprovementAndFallsOtherwise) {
  const AlphaRuleOptions o{0.5, 1.05, 0.8, 0.1, true};
  EXPECT_EQ(UpdateAlphaOnProgress(0.5, true, o), 0.5 * 1.05);
  EXPECT_EQ(UpdateAlphaOnProgress(0.5, false, o), 0.5 / 1.05);
  EXPECT_EQ(UpdateAlphaOnProgress(0.79, true, o), 0.8);
  EXPECT_EQ(UpdateAlphaOnProgress(0.101, false, o), 0.1);
  AlphaRuleOptions fixed = o;
  fixed.adaptive = false;
  EXPECT_EQ(UpdateAlphaOnProgress(0.5, true, fixed), 0.5);
}

// The whole reason is checked: the field, its value and the bound, not a field name that any message about
// alpha could contain.
TEST(AlphaRule, InvalidOptionsNameTheFieldAndValue) {
  Refusal why;
  AlphaRuleOptions o;
  o.alpha_min = 0.8;  // above alpha_max = 0.7
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "alpha_min", "0.8", "must be <= alpha_max = 0.7", "alpha-min"));
  o = {};
  o.delta = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "delta", "1", "must be a finite number > 1", "delta"));
  o = {};
  o.alpha_max = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "alpha_max", "1", "must be in (0, 1)", "alpha-max"));
  o = {};
  o.alpha_min = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "alpha_min", "0", "must be in (0, 1)", "alpha-min"));
  o = {};
  o.alpha0 = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "alpha0", "1.5", "must be in (0, 1)", "alpha0"));
}

}  // namespace
}  // namespace sges
