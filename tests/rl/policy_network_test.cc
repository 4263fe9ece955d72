#include "sges/rl/policy_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sges/core/rng.h"

namespace sges::rl {
namespace {

Eigen::VectorXd Act(const PolicyNetwork& net, const Eigen::VectorXd& theta, const Eigen::VectorXd& z) {
  Eigen::VectorXd action(net.action_size());
  PolicyScratch scratch;
  net.Act(theta, z, action, &scratch);
  return action;
}

// Eigen's vectorised tanh may differ from std::tanh in the last bits: 1e-14 is about 50 ulp at these
// magnitudes, far below any layout mistake (which changes the result in its first digits).
constexpr double kTanhTolerance = 1e-14;

// One hidden layer, 2 -> 2 -> 1, every number written out:
//   W1 = [[0.5, 0.25], [-1, 0]], b1 = (0.5, 1), z = (1, -2): W1 z + b1 = (0.5 - 0.5 + 0.5, -1 + 0 + 1)
//   = (0.5, 0), h = (tanh 0.5, 0); W2 = [2, 3], b2 = -0.1: a = 2 tanh 0.5 - 0.1 = 0.8242343145200195
//   (tanh 0.5 = 0.46211715726000974).
TEST(PolicyNetwork, OneHiddenLayerForwardPassEqualsTheHandComputation) {
  const PolicyNetwork net(2, 1, {2});
  ASSERT_EQ(net.parameter_count(), 2 * 2 + 2 + 1 * 2 + 1);
  Eigen::VectorXd theta(9);
  theta << 0.5, 0.25, -1, 0,  // W1, row-major
      0.5, 1,                 // b1
      2, 3,                   // W2
      -0.1;                   // b2
  const Eigen::VectorXd a = Act(net, theta, Eigen::Vector2d(1, -2));
  ASSERT_EQ(a.size(), 1);
  EXPECT_NEAR(a[0], 0.8242343145200195, kTanhTolerance);
}

// Two hidden layers, 1 -> 2 -> 1 -> 2:
//   W1 = (0.25, -0.5)^T, b1 = (0, 1), z = 2: h1 = (tanh 0.5, tanh 0) = (tanh 0.5, 0);
//   W2 = [2, 7], b2 = -1: h2 = tanh(2 tanh 0.5 - 1) = tanh(-0.07576568547998053) = -0.07562104149786411;
//   W3 = (3, -4)^T, b3 = (0.5, 0): a = (3 h2 + 0.5, -4 h2) = (0.27313687550640764, 0.30248416599145644)
//   (the decimals from Python's math.tanh).
TEST(PolicyNetwork, TwoHiddenLayersForwardPassEqualsTheHandComputation) {
  const PolicyNetwork net(1, 2, {2, 1});
  ASSERT_EQ(net.parameter_count(), (2 * 1 + 2) + (1 * 2 + 1) + (2 * 1 + 2));
  Eigen::VectorXd theta(11);
  theta << 0.25, -0.5, 0, 1,  // W1, b1
      2, 7, -1,               // W2, b2
      3, -4, 0.5, 0;          // W3, b3
  const Eigen::VectorXd a = Act(net, theta, Eigen::VectorXd::Constant(1, 2.0));
  ASSERT_EQ(a.size(), 2);
  EXPECT_NEAR(a[0], 0.27313687550640764, kTanhTolerance);
  EXPECT_NEAR(a[1], 0.30248416599145644, kTanhTolerance);
}

TEST(PolicyNetwork, TheLinearPolicyIsRowMajorW) {
  const PolicyNetwork net(3, 2);
  ASSERT_EQ(net.parameter_count(), 6);
  EXPECT_TRUE(net.linear());
  Eigen::VectorXd theta(6);
  theta << 1, 2, 3, 4, 5, 6;  // W = [[1, 2, 3], [4, 5, 6]]
  const Eigen::VectorXd a = Act(net, theta, Eigen::Vector3d(1, 0, -1));
  EXPECT_EQ(a, Eigen::Vector2d(1 - 3, 4 - 6));  // exact: integers
}

// The count is the sum over layers of out x in + out, and every one of those parameters is read: changing
// any single one changes the action (from a random theta and input, where no unit is exactly 0).
TEST(PolicyNetwork, ParameterCountIsTheSumOfTheLayersAndEveryParameterCounts) {
  EXPECT_EQ(PolicyNetwork(17, 6).parameter_count(), 102);
  EXPECT_EQ(PolicyNetwork(17, 6, {64}).parameter_count(), (64 * 17 + 64) + (6 * 64 + 6));
  EXPECT_EQ(PolicyNetwork(17, 6, {64, 64}).parameter_count(), (64 * 17 + 64) + (64 * 64 + 64) + (6 * 64 + 6));
  EXPECT_EQ(PolicyNetwork(11, 3, {64, 64}).parameter_count(), 5123);
  for (const PolicyNetwork& net :
       {PolicyNetwork(4, 2), PolicyNetwork(4, 2, {5}), PolicyNetwork(4, 2, {5, 3})}) {
    Rng rng(3, RngDomain::kUser);
    Eigen::VectorXd theta(net.parameter_count()), z(4);
    for (double& v : theta) v = rng.Normal();
    for (double& v : z) v = rng.Normal();
    const Eigen::VectorXd base = Act(net, theta, z);
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      Eigen::VectorXd moved = theta;
      moved[i] += 0.5;
      EXPECT_NE(Act(net, moved, z), base) << "parameter " << i << " of " << theta.size() << " is not read";
    }
  }
}

TEST(PolicyNetwork, RefusesSizesBelowOne) {
  EXPECT_THROW(PolicyNetwork(0, 2), std::invalid_argument);
  EXPECT_THROW(PolicyNetwork(3, 0), std::invalid_argument);
  EXPECT_THROW(PolicyNetwork(3, 2, {4, 0}), std::invalid_argument);
}

TEST(PolicyNetwork, TheLinearPolicyStartsAtZero) {
  EXPECT_EQ(PolicyNetwork(17, 6).InitialParameters(5), Eigen::VectorXd::Zero(102));
}

// An MLP starts with N(0, 1/in) hidden weights, zero biases and a zero output layer: the action 0, as the
// linear policy. The draws are the seed's: the same seed gives the same theta, another seed another.
TEST(PolicyNetwork, AnMlpStartsWithScaledHiddenWeightsAndAZeroOutput) {
  const int obs = 17, act = 6, h1 = 64, h2 = 32;
  const PolicyNetwork net(obs, act, {h1, h2});
  const Eigen::VectorXd theta = net.InitialParameters(2016);
  ASSERT_EQ(theta.size(), net.parameter_count());
  EXPECT_EQ(theta, net.InitialParameters(2016));
  EXPECT_NE(theta, net.InitialParameters(2017));
  const auto w1 = theta.segment(0, h1 * obs), b1 = theta.segment(h1 * obs, h1);
  const auto w2 = theta.segment(h1 * obs + h1, h2 * h1), b2 = theta.segment(h1 * obs + h1 + h2 * h1, h2);
  const auto out = theta.tail(act * h2 + act);
  EXPECT_TRUE(b1.isZero(0.0));
  EXPECT_TRUE(b2.isZero(0.0));
  EXPECT_TRUE(out.isZero(0.0));
  // The sample std of m standard-normal draws scaled by s has a relative standard error of about
  // 1 / sqrt(2 m): 2.1% for the 1088 entries of W1, 1.6% for the 2048 of W2. Tolerance 10%: five of them.
  const auto rms = [](const auto& v) { return std::sqrt(v.squaredNorm() / static_cast<double>(v.size())); };
  EXPECT_NEAR(rms(w1) * std::sqrt(double{obs}), 1.0, 0.1);
  EXPECT_NEAR(rms(w2) * std::sqrt(double{h1}), 1.0, 0.1);
  EXPECT_EQ(std::abs(w1.mean()) < 0.1 / std::sqrt(double{obs}), true);
  Rng rng(1, RngDomain::kUser);
  Eigen::VectorXd z(obs);
  for (double& v : z) v = rng.Normal();
  EXPECT_EQ(Act(net, theta, z), Eigen::VectorXd::Zero(act));
}

}  // namespace
}  // namespace sges::rl
