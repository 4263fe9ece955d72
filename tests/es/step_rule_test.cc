#include "sges/es/step_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace sges
