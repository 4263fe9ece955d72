#include "sges/problems/functions.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sges/core/format.h"
#include "sges/core/rng.h"

namespace sges {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

BenchmarkFunction::BenchmarkFunction(int n) : n_(n) {
  if (n < 1) throw std::invalid_argument("dimension (" + Str(n) + ") must be >= 1");
}

double Sphere::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const {
  return x.squaredNorm();
}

void Sphere::Gradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad) const {
  grad = 2.0 * x;
}

double Rosenbrock::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const {
  if (n_ < 2) return 0.0;
  const auto head = x.head(n_ - 1).array();
  const auto tail = x.tail(n_ - 1).array();
  return (100.0 * (head.square() - tail).square() + (head - 1.0).square()).sum();
}

void Rosenbrock::Gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                          Eigen::Ref<Eigen::VectorXd> grad) const {
  grad.setZero();
  for (int i = 0; i + 1 < n_; ++i) {
    const double d = x[i] * x[i] - x[i + 1];
    grad[i] += 400.0 * d * x[i] + 2.0 * (x[i] - 1.0);
    grad[i + 1] -= 200.0 * d;
  }
}

double Rastrigin::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const {
  return 10.0 * (n_ - (kTwoPi * x.array()).cos().sum()) + x.squaredNorm();
}

void Rastrigin::Gradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad) const {
  grad = (10.0 * kTwoPi * (kTwoPi * x.array()).sin() + 2.0 * x.array()).matrix();
}

Lunacek::Lunacek(int n) : BenchmarkFunction(n), mu1_(2.5) {
  const double s = 1.0 - 1.0 / (2.0 * std::sqrt(n + 20.0) - 8.2);
  mu2_ = -std::sqrt(std::fabs(mu1_ * mu1_ - 1.0) / s);
}

double Lunacek::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const {
  const double first = (x.array() - mu1_).square().sum();
  const double second = n_ + (x.array() - mu2_).square().sum();
  const double third = (1.0 - (kTwoPi * (x.array() - mu1_)).cos()).sum();
  return std::min(first, second) + 10.0 * third;
}

void Lunacek::Gradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad) const {
  const double first = (x.array() - mu1_).square().sum();
  const double second = n_ + (x.array() - mu2_).square().sum();
  const double mu = first <= second ? mu1_ : mu2_;
  grad = (2.0 * (x.array() - mu) + 10.0 * kTwoPi * (kTwoPi * (x.array() - mu1_)).sin()).matrix();
}

std::vector<std::string> BenchmarkFunctionNames() { return {"sphere", "rosenbrock", "rastrigin", "lunacek"}; }

std::unique_ptr<BenchmarkFunction> MakeBenchmarkFunction(const std::string& name, int n) {
  if (name == "sphere") return std::make_unique<Sphere>(n);
  if (name == "rosenbrock") return std::make_unique<Rosenbrock>(n);
  if (name == "rastrigin") return std::make_unique<Rastrigin>(n);
  if (name == "lunacek") return std::make_unique<Lunacek>(n);
  throw std::invalid_argument("function: unknown value '" + name +
                              "' (expected sphere, rosenbrock, rastrigin or lunacek)");
}

Eigen::VectorXd InitialPoint(std::uint64_t seed, int n) {
  if (n < 1) throw std::invalid_argument("InitialPoint: n = " + std::to_string(n) + " must be >= 1");
  Eigen::VectorXd x(n);
  Rng rng(seed, RngDomain::kInitialPoint);
  rng.FillNormal(std::span<double>(x.data(), static_cast<size_t>(n)));
  return x;
}

}  // namespace sges
