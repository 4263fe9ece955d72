#include "sges/problems/functions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sges/core/rng.h"

namespace sges {
namespace {

double F(const BenchmarkFunction& f, const Eigen::VectorXd& x) { return f.Evaluate(x, EvalKey{}); }

TEST(Functions, ValuesAtKnownPoints) {
  const int n = 4;
  Eigen::VectorXd x(n);
  x << 1, -2, 0.5, 3;
  EXPECT_DOUBLE_EQ(F(Sphere(n), x), 1 + 4 + 0.25 + 9);
  // 100 (1 - -2)^2 + 0 + 100 (4 - 0.5)^2 + 9 + 100 (0.25 - 3)^2 + 0.25
  EXPECT_DOUBLE_EQ(F(Rosenbrock(n), x), 900 + 0 + 1225 + 9 + 756.25 + 0.25);
  EXPECT_DOUBLE_EQ(F(Rosenbrock(n), Eigen::VectorXd::Ones(n)), 0.0);
  // Rastrigin at integers: cos terms are 1, so only the squares remain.
  Eigen::VectorXd z(3);
  z << 1, -2, 3;
  EXPECT_NEAR(F(Rastrigin(3), z), 14.0, 1e-12);
  Eigen::VectorXd h = Eigen::VectorXd::Constant(2, 0.5);
  EXPECT_NEAR(F(Rastrigin(2), h), 10 * (2 + 2) + 0.5, 1e-12);
  EXPECT_NEAR(F(Rastrigin(n), Eigen::VectorXd::Zero(n)), 0.0, 1e-12);
}

TEST(Functions, LunacekMatchesNevergradConstants) {
  const int n = 1000;
  Lunacek f(n);
  const double s = 1.0 - 1.0 / (2.0 * std::sqrt(n + 20.0) - 8.2);
  EXPECT_DOUBLE_EQ(f.mu2(), -std::sqrt(std::fabs(2.5 * 2.5 - 1.0) / s));
  EXPECT_NEAR(F(f, Eigen::VectorXd::Constant(n, 2.5)), 0.0, 1e-9);
  // At mu2 the second sphere is n and the cosine term is 10 sum (1 - cos 2pi (mu2 - mu1)).
  const double at_mu2 = n + 10.0 * n * (1 - std::cos(2 * std::numbers::pi * (f.mu2() - 2.5)));
  EXPECT_NEAR(F(f, Eigen::VectorXd::Constant(n, f.mu2())), at_mu2, 1e-6 * at_mu2);
}

TEST(Functions, GradientsMatchCentralDifferences) {
  const int n = 12;
  for (const std::string& name : BenchmarkFunctionNames()) {
    auto f = MakeBenchmarkFunction(name, n);
    Eigen::VectorXd x = 0.7 * InitialPoint(31, n);
    Eigen::VectorXd g(n);
    f->Gradient(x, g);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = x, b = x;
      a[i] += h;
      b[i] -= h;
      const double fd = (F(*f, a) - F(*f, b)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-5 * std::max(1.0, std::fabs(fd))) << name << " coordinate " << i;
    }
  }
}

TEST(Functions, UnknownNameThrowsNamingIt) {
  try {
    MakeBenchmarkFunction("ackley", 3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("function: unknown value 'ackley' (expected ", 0), 0u) << e.what();
  }
}

TEST(Functions, InitialPointIsAFunctionOfTheSeed) {
  EXPECT_EQ(InitialPoint(2016, 50), InitialPoint(2016, 50));
  EXPECT_NE(InitialPoint(2016, 50), InitialPoint(2017, 50));
}

TEST(Functions, InitialPointRejectsANonPositiveDimension) {
  for (int n : {0, -1}) {
    try {
      InitialPoint(1, n);
      ADD_FAILURE() << "no exception for " << n;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "InitialPoint: n = " + std::to_string(n) + " must be >= 1");
    }
  }
}

}  // namespace
}  // namespace sges
