#include "sges/es/step_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "edited_state.h"

namespace sges {
namespace {

TEST(StepRule, SgdMovesAgainstTheGradient) {
  StepOptions o;
  o.learning_rate = 0.1;
  StepRule r(2, o);
  Eigen::VectorXd x(2), g(2);
  x << 1, 2;
  g << 10, -20;
  r.Apply(g, x);
  EXPECT_NEAR(x[0], 0.0, 1e-15);  // 1 - 0.1 * 10, fused or not
  EXPECT_NEAR(x[1], 4.0, 1e-15);
}

TEST(StepRule, MomentumIsTheAuthorsExponentialAverage) {
  StepOptions o;
  o.kind = StepKind::kMomentum;
  o.learning_rate = 1.0;
  o.momentum = 0.9;
  StepRule r(1, o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1), g = Eigen::VectorXd::Ones(1);
  r.Apply(g, x);  // v = 0.1
  EXPECT_DOUBLE_EQ(x[0], -0.1);
  r.Apply(g, x);  // v = 0.19
  EXPECT_DOUBLE_EQ(x[0], -0.1 - (0.9 * 0.1 + 0.1));
}

TEST(StepRule, AdamFirstStepIsLearningRateTimesSign) {
  StepOptions o;
  o.kind = StepKind::kAdam;
  o.learning_rate = 0.01;
  StepRule r(2, o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), g(2);
  g << 3, -0.5;
  r.Apply(g, x);
  EXPECT_NEAR(x[0], -0.01, 1e-9);
  EXPECT_NEAR(x[1], 0.01, 1e-9);
}

TEST(StepRule, InvalidOptionsNameTheField) {
  std::string why;
  StepOptions o;
  o.learning_rate = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("learning_rate = 0"), std::string::npos);
  o = {};
  o.momentum = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("momentum = 1"), std::string::npos);
  EXPECT_THROW(StepKindFromString("rmsprop"), std::invalid_argument);
}

// Moments and a step count no sequence of finite estimates produces are refused, and the rule is kept.
TEST(StepRule, LoadStateRefusesMomentsAndCountsNoRunProduces) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  StepOptions o;
  o.kind = StepKind::kAdam;
  StepRule a(3, o), b(3, o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), g(3);
  g << 1e300, -2, 0;
  a.Apply(g, x);
  a.Apply(g, x);
  b.Apply(-g, x);
  nlohmann::json saved;
  a.SaveState(&saved);
  EXPECT_TRUE(std::isinf(saved.at("v").at(0).get<double>()));  // (1e300)^2 overflows: reachable, and loads
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefusedAndKept(b, Edited(saved, "/steps", -1), "StepRule: saved steps = -1 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/m/1", nan), "StepRule: saved m[1] = nan is not a number");
  ExpectRefusedAndKept(b, Edited(saved, "/v/2", -0.5), "StepRule: saved v[2] = -0.5 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/v/0", nan), "StepRule: saved v[0] = nan must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/m", std::vector<double>(2, 0.0)), "wrong size");
  b.LoadState(saved);
  nlohmann::json back;
  b.SaveState(&back);
  EXPECT_EQ(nlohmann::json::to_cbor(back), nlohmann::json::to_cbor(saved));
}

// A kind cast in from an integer that names no rule would make Apply do nothing at all.
TEST(StepRule, KindOutsideTheEnumIsRefusedNamingTheValue) {
  StepOptions o;
  o.kind = static_cast<StepKind>(7);
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "kind = 7 is not a StepKind (sgd, momentum or adam)");
  try {
    StepRule rule(3, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "StepOptions: kind = 7 is not a StepKind (sgd, momentum or adam)");
  }
  o.kind = static_cast<StepKind>(-1);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("kind = -1"), std::string::npos) << why;
  for (StepKind kind : {StepKind::kSgd, StepKind::kMomentum, StepKind::kAdam}) {
    o.kind = kind;
    EXPECT_TRUE(o.IsValid(&why)) << ToString(kind);
  }
}

// A kind cast in from an integer is named as invalid, never as one of the kinds (a config written with that
// name would be read back as a valid kind), and the name does not parse.
TEST(StepRule, ToStringNamesAKindOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<StepKind>(7)), "invalid StepKind (7)");
  EXPECT_EQ(ToString(static_cast<StepKind>(-1)), "invalid StepKind (-1)");
  EXPECT_THROW(StepKindFromString(ToString(static_cast<StepKind>(7))), std::invalid_argument);
  for (StepKind kind : {StepKind::kSgd, StepKind::kMomentum, StepKind::kAdam}) {
    EXPECT_EQ(StepKindFromString(ToString(kind)), kind);
  }
}

}  // namespace
}  // namespace sges
