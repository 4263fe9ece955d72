#include "sges/es/step_rule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "edited_state.h"
#include "refusal.h"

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

// Weight decay c steps along g + c x, whatever the rule: here SGD, x <- x - lr (g + c x).
TEST(StepRule, WeightDecayAddsCTimesTheIterateToTheEstimate) {
  StepOptions o;
  o.learning_rate = 0.5;
  o.weight_decay = 0.25;
  StepRule r(2, o);
  Eigen::VectorXd x(2), g(2);
  x << 4, -8;
  g << 1, 1;
  r.Apply(g, x);
  EXPECT_EQ(x[0], 4 - 0.5 * (1 + 0.25 * 4));    // 2.5: every term is exact in binary
  EXPECT_EQ(x[1], -8 - 0.5 * (1 + 0.25 * -8));  // -7.5
  o.kind = StepKind::kMomentum;
  o.momentum = 0.5;
  StepRule m(1, o);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 2.0), h = Eigen::VectorXd::Zero(1);
  m.Apply(h, y);  // v = 0.5 (0 + 0.25 * 2) = 0.25; y = 2 - 0.5 * 0.25
  EXPECT_EQ(y[0], 1.875);
  o.weight_decay = -1;
  Refusal why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.key, "weight-decay");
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

// Three Adam steps worked by hand (Kingma & Ba 2015, Algorithm 1, with bias correction) with
// beta1 = 1/2, beta2 = 3/4 and lr = 1, for which every moment is a short binary fraction. Coordinate 0
// sees the gradients 1, -2, 3:
//   t = 1: m = 1/2,   v = 1/4;     m^ = (1/2) / (1/2) = 1,     v^ = (1/4) / (1/4) = 1
//   t = 2: m = -3/4,  v = 19/16;   m^ = (-3/4) / (3/4) = -1,   v^ = (19/16) / (7/16) = 19/7
//   t = 3: m = 9/8,   v = 201/64;  m^ = (9/8) / (7/8) = 9/7,   v^ = (201/64) / (37/64) = 201/37
// and each step moves x by -m^ / (sqrt(v^) + eps). Coordinate 1 sees -4 every time: m^ = -4 and v^ = 16 at
// every t, so it moves by 4 / (4 + eps) each step. The bound is a few ulp of the values (|x| < 4).
TEST(StepRule, AdamFollowsTheHandComputedStepsWithBiasCorrection) {
  StepOptions o;
  o.kind = StepKind::kAdam;
  o.learning_rate = 1.0;
  o.beta1 = 0.5;
  o.beta2 = 0.75;
  o.epsilon = 1e-3;  // large enough that a misplaced epsilon shows
  const double eps = o.epsilon;
  StepRule r(2, o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), g(2);
  const double expected0[] = {-1 / (1 + eps), 1 / (std::sqrt(19.0 / 7) + eps),
                              -(9.0 / 7) / (std::sqrt(201.0 / 37) + eps)};
  const double gradients0[] = {1, -2, 3};
  double x0 = 0, x1 = 0;
  for (int t = 0; t < 3; ++t) {
    g << gradients0[t], -4;
    r.Apply(g, x);
    x0 += expected0[t];
    x1 += 4 / (4 + eps);
    EXPECT_NEAR(x[0], x0, 1e-14) << "step " << t + 1;
    EXPECT_NEAR(x[1], x1, 1e-14) << "step " << t + 1;
  }
  EXPECT_EQ(r.steps(), 3);
}

// Over 200 steps with the default betas and gradients that change in size and sign, the rule follows the
// same formulas written out here: m <- b1 m + (1 - b1) g, v <- b2 v + (1 - b2) g^2,
// x <- x - lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps). The bound is 1e-12 relative to the
// largest |x|: the two round the same expressions in a different order, by about 1e-16 a step.
TEST(StepRule, AdamMatchesTheFormulasOverManySteps) {
  StepOptions o;
  o.kind = StepKind::kAdam;
  o.learning_rate = 0.05;
  StepRule r(3, o);
  const double b1 = o.beta1, b2 = o.beta2;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), g(3);
  double xe[3] = {0, 0, 0}, m[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (int t = 1; t <= 200; ++t) {
    g << std::sin(0.3 * t) * 10, (t % 7 == 0 ? -50.0 : 0.5), std::exp(-0.02 * t) * (t % 2 ? 1 : -3);
    r.Apply(g, x);
    for (int i = 0; i < 3; ++i) {
      m[i] = b1 * m[i] + (1 - b1) * g[i];
      v[i] = b2 * v[i] + (1 - b2) * g[i] * g[i];
      const double m_hat = m[i] / (1 - std::pow(b1, t)), v_hat = v[i] / (1 - std::pow(b2, t));
      xe[i] -= o.learning_rate * m_hat / (std::sqrt(v_hat) + o.epsilon);
    }
    const double scale = std::max({1.0, std::fabs(xe[0]), std::fabs(xe[1]), std::fabs(xe[2])});
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(x[i], xe[i], 1e-12 * scale) << "step " << t << ", entry " << i;
  }
}

TEST(StepRule, InvalidOptionsNameTheField) {
  Refusal why;
  StepOptions o;
  o.learning_rate = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "learning_rate", "0", "must be a finite number > 0", "lr"));
  o = {};
  o.momentum = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "momentum", "1", "must be in [0, 1)", "momentum"));
  o = {};
  o.beta2 = -0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "beta2", "-0.5", "must be in [0, 1)", "adam-beta2"));
  try {
    StepKindFromString("rmsprop");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "step: unknown value 'rmsprop' (expected sgd, momentum or adam)");
  }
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
  // (1e300)^2 no longer overflows: v is kept times 4^-e.
  EXPECT_TRUE(std::isfinite(saved.at("v").at(0).get<double>()));
  ASSERT_TRUE(saved.contains("v_exponent"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const nlohmann::json& e : {nlohmann::json(-1), nlohmann::json(2.5), nlohmann::json(2000)}) {
    ExpectRefusedAndKept(b, Edited(saved, "/v_exponent", e),
                         "StepRule: saved v_exponent = " + e.dump() + " must be a whole number in [0, 1024]");
  }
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

// Adam's step does not change when the estimates and epsilon are scaled by the same factor. At 2^700 the
// squares overflowed: v was inf and every step 0. The second moment is now kept times 4^-e, so the scaled
// rule follows the plain one (to 1e-12 relative: powers of two scale exactly, and no entry of (2^-e g)^2
// underflows here), also through a save and load. Then, given ordinary estimates, its scale returns to 0
// once v has decayed (beta2 = 0.5 for a quick decay), and it saves the state of an unscaled rule.
TEST(StepRule, AdamFollowsTheSameStepsAtExtremeScales) {
  StepOptions plain;
  plain.kind = StepKind::kAdam;
  plain.learning_rate = 0.01;
  plain.beta2 = 0.5;
  StepOptions scaled = plain;
  const double c = std::ldexp(1.0, 700);
  scaled.epsilon = plain.epsilon * c;
  StepRule a(4, plain), b(4, scaled);
  Eigen::VectorXd xa = Eigen::VectorXd::Zero(4), xb = Eigen::VectorXd::Zero(4), g(4);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int t = 0; t < 600; ++t) {
    for (int i = 0; i < 4; ++i) g[i] = normal(rng) * (i + 1);
    a.Apply(g, xa);
    b.Apply(c * g, xb);
    if (t == 300) {
      nlohmann::json saved;
      b.SaveState(&saved);
      EXPECT_GT(saved.at("v_exponent").get<int>(), 0);
      StepRule restored(4, scaled);
      restored.LoadState(saved);
      b = restored;
    }
    ASSERT_LE((xa - xb).cwiseAbs().maxCoeff(), 1e-12 * xa.cwiseAbs().maxCoeff()) << t;
  }
  EXPECT_GT(xa.cwiseAbs().minCoeff(), 0.0);  // it moved
  // sqrt(v) falls by 2^-0.5 a step from 2^~700; the scale steps down by 2^100 at a time behind it.
  for (int t = 0; t < 2000; ++t) {
    for (int i = 0; i < 4; ++i) g[i] = normal(rng);
    b.Apply(g, xb);
    ASSERT_TRUE(xb.allFinite()) << t;
  }
  nlohmann::json end;
  b.SaveState(&end);
  EXPECT_FALSE(end.contains("v_exponent")) << end.dump();
}

// A kind cast in from an integer that names no rule would make Apply do nothing at all.
TEST(StepRule, KindOutsideTheEnumIsRefusedNamingTheValue) {
  StepOptions o;
  o.kind = static_cast<StepKind>(7);
  Refusal why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "kind", "7", "is not a StepKind (sgd, momentum or adam)", "step"));
  try {
    StepRule rule(3, o);
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_EQ(std::string(e.what()), "StepOptions: kind = 7 is not a StepKind (sgd, momentum or adam)");
    EXPECT_EQ(e.key(), "step");
  }
  o.kind = static_cast<StepKind>(-1);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "kind", "-1", "is not a StepKind (sgd, momentum or adam)"));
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
