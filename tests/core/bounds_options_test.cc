#include "sges/core/bounds_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sges/core/box.h"

namespace sges {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd Vec(std::vector<double> v) { return Eigen::Map<Eigen::VectorXd>(v.data(), v.size()); }

// Returns the refusal of bounds for dimension n (empty if accepted).
Refusal RefusalOf(const BoundsOptions& bounds, int n) {
  Refusal why;
  const bool valid = bounds.IsValid(n, &why);
  EXPECT_EQ(valid, !why);
  return why;
}

TEST(BoundsOptions, DefaultIsUnboundedAndScalarOrPerCoordinateBoundsAreAccepted) {
  EXPECT_FALSE(BoundsOptions{}.bounded());
  EXPECT_TRUE(BoundsOptions{}.IsValid(5));
  EXPECT_TRUE(BoundsOptions::Uniform(-5, 5).IsValid(5));
  EXPECT_TRUE(BoundsOptions::PerCoordinate(Vec({0, 1, 2}), Vec({1, 2, 3})).IsValid(3));
  BoundsOptions one_sided;
  one_sided.lower = Vec({0});
  EXPECT_TRUE(one_sided.bounded());
  EXPECT_TRUE(one_sided.IsValid(4));
  BoundsOptions mixed;  // a scalar on one side, one per coordinate on the other
  mixed.lower = Vec({-1});
  mixed.upper = Vec({0, 1, 2});
  EXPECT_TRUE(mixed.IsValid(3));
}

TEST(BoundsOptions, RefusesLowerNotBelowUpperNamingTheFieldAndValues) {
  Refusal r = RefusalOf(BoundsOptions::Uniform(5, 5), 3);
  EXPECT_EQ(r.Text(), "lower = 5 must be < upper = 5");
  EXPECT_EQ(r.key, "lower");
  r = RefusalOf(BoundsOptions::Uniform(2, -1), 3);
  EXPECT_EQ(r.Text(), "lower = 2 must be < upper = -1");
  r = RefusalOf(BoundsOptions::PerCoordinate(Vec({0, 3, 0}), Vec({1, 2, 1})), 3);
  EXPECT_EQ(r.Text(), "lower = 3 must be < upper[1] = 2 (coordinate 1)");
}

TEST(BoundsOptions, RefusesAWrongNumberOfEntriesAndNonFiniteOnes) {
  Refusal r = RefusalOf(BoundsOptions::PerCoordinate(Vec({0, 0}), Vec({1})), 3);
  EXPECT_EQ(r.Text(), "lower = 0,0 must have 1 entry or n = 3, not 2");
  r = RefusalOf(BoundsOptions::PerCoordinate(Vec({0}), Vec({1, 2, 3, 4})), 3);
  EXPECT_EQ(r.Text(), "upper = 1,2,3,4 must have 1 entry or n = 3, not 4");
  r = RefusalOf(BoundsOptions::Uniform(-kInf, 1), 3);
  EXPECT_EQ(r.Text(), "lower = -inf must be a finite number");
  r = RefusalOf(BoundsOptions::PerCoordinate(Vec({0}), Vec({1, std::nan(""), 3})), 3);
  EXPECT_EQ(r.field, "upper");
  EXPECT_EQ(r.value, "1,nan,3");
  EXPECT_EQ(r.reason, "has entry 1 = nan: each must be a finite number");
}

TEST(BoundsOptions, KeysTakeOneNumberACommaListOrAJsonArray) {
  const auto& d = BoundsOptions::Description();
  BoundsOptions b;
  d.SetText(&b, "lower", "-5");
  EXPECT_EQ(b.lower, Vec({-5}));
  d.SetText(&b, "upper", " 1, 2.5 ,3 ");  // spaces around the numbers are allowed
  EXPECT_EQ(b.upper, Vec({1, 2.5, 3}));
  EXPECT_EQ(ToText(d.Get(b, "upper")), "1,2.5,3");
  EXPECT_EQ(d.ToJson(b), nlohmann::json::parse(R"({"lower": [-5.0], "upper": [1.0, 2.5, 3.0]})"));
  BoundsOptions back;
  d.FromJson(d.ToJson(b), &back);
  EXPECT_EQ(back.lower, b.lower);
  EXPECT_EQ(back.upper, b.upper);
  d.FromJson(nlohmann::json::parse(R"({"lower": 2})"), &back);  // a number is a list of one
  EXPECT_EQ(back.lower, Vec({2}));
  d.SetText(&back, "lower", "");  // blank: no bound
  EXPECT_EQ(back.lower.size(), 0);
  for (const std::string bad : {"abc", "1,,2", "1,", "1;2", "nan", "1,inf"}) {
    try {
      d.SetText(&b, "lower", bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.key(), "lower");
      EXPECT_EQ(e.value(), bad);
    }
  }
  EXPECT_THROW(d.FromJson(nlohmann::json::parse(R"({"lower": [1, "a"]})"), &b), OptionError);
  EXPECT_THROW(d.FromJson(nlohmann::json::parse(R"({"lower": [1, null]})"), &b), OptionError);
}

TEST(BoundsOptions, StartOutsideNoteNamesTheFirstCoordinateOutsideAndTheCount) {
  EXPECT_EQ(StartOutsideNote(BoundsOptions{}, Vec({1e300, -3})), "");
  EXPECT_EQ(StartOutsideNote(BoundsOptions::Uniform(-5, 5), Vec({5, -5, 0})), "");
  EXPECT_EQ(StartOutsideNote(BoundsOptions::Uniform(-5, 5), Vec({1, 7, -6})),
            "x0[1] = 7 is above upper = 5 (2 of 3 coordinates outside): the strategy starts from its "
            "projection onto the box");
  EXPECT_EQ(StartOutsideNote(BoundsOptions::PerCoordinate(Vec({0, 1}), Vec({2, 3})), Vec({0.5, 0.5})),
            "x0[1] = 0.5 is below lower[1] = 1 (1 of 2 coordinates outside): the strategy starts from its "
            "projection onto the box");
}

TEST(Box, ResolvesEachSideToNBoundsAndRepairsByItsRule) {
  BoundsOptions b;
  b.lower = Vec({-1});
  b.upper = Vec({1, 2, 3});
  const Box clip(b, 3, BoxRepair::kProjection);
  EXPECT_TRUE(clip.bounded());
  EXPECT_EQ(clip.lower(), Vec({-1, -1, -1}));
  EXPECT_EQ(clip.upper(), Vec({1, 2, 3}));
  Eigen::VectorXd x = Vec({-7, 1.5, 9});
  EXPECT_EQ(clip.FirstOutside(x), 0);
  EXPECT_EQ(clip.CountOutside(x), 2);
  clip.Repair(x);
  EXPECT_EQ(x, Vec({-1, 1.5, 3}));
  EXPECT_EQ(clip.FirstOutside(x), -1);

  const Box transform(b, 3, BoxRepair::kTransformation);
  x = Vec({-7, 1.5, 9});
  transform.Repair(x);
  EXPECT_EQ(transform.FirstOutside(x), -1);
  EXPECT_EQ(x[1], 1.5);  // in the linear part
  Eigen::VectorXd p = Vec({-7, 1.5, 9});
  transform.Project(p);
  EXPECT_EQ(p, Vec({-1, 1.5, 3}));

  BoundsOptions lower_only;
  lower_only.lower = Vec({0});
  const Box half(lower_only, 2, BoxRepair::kProjection);
  EXPECT_EQ(half.upper(), Vec({kInf, kInf}));
  x = Vec({-1, 1e300});
  half.Repair(x);
  EXPECT_EQ(x, Vec({0, 1e300}));

  const Box none(BoundsOptions{}, 2, BoxRepair::kTransformation);
  EXPECT_FALSE(none.bounded());
  x = Vec({-1e300, 5});
  none.Repair(x);
  EXPECT_EQ(x, Vec({-1e300, 5}));
}

}  // namespace
}  // namespace sges
