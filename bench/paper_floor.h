// The function-evaluation floor of the paper's black-box run, shared by the benchmarks that report
// ratios to it: Sphere (n = 1000) evaluated at 1e5 pre-drawn points while the antithetic estimate is
// accumulated, drawing no random numbers.
#pragma once

#include <benchmark/benchmark.h>
#include <sys/mman.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include "sges/core/noise_table.h"
#include "sges/problems/functions.h"

namespace sges_bench {

/// The paper's black-box setting: n, pairs per iteration, iterations (1e5 evaluations) and seed.
inline constexpr int kN = 1000;
inline constexpr int kPairs = 50;
inline constexpr int kIterations = 1000;
inline constexpr std::uint64_t kSeed = 2016;

/// The 1e5 distinct points (800 MB), drawn once per process before any timing.
///
/// They sit on transparent huge pages like the noise table, so that the floor is not slowed by TLB misses
/// the runs it is compared with do not have.
inline const Eigen::MatrixXd& FloorPoints() {
  static const Eigen::MatrixXd points = [] {
    Eigen::MatrixXd p(kN, 2 * kPairs * kIterations);
    const auto begin = reinterpret_cast<std::uintptr_t>(p.data());
    const std::uintptr_t huge = std::uintptr_t{1} << 21;
    const std::uintptr_t first = (begin + huge - 1) & ~(huge - 1);
    const std::uintptr_t last = (begin + p.size() * sizeof(double)) & ~(huge - 1);
    if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
    const auto table = sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN));
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      p.col(j) = Eigen::Map<const Eigen::VectorXd>(table->data((j * 7919) % (table->size() - kN)), kN);
    }
    return p;
  }();
  return points;
}

/// Evaluates Sphere at every floor point through the virtual Objective interface and accumulates
/// g += (f(x_2i) - f(x_2i+1)) x_2i; returns the wall seconds.
inline double RunFloor() {
  const sges::Sphere f(kN);
  const sges::Objective& obj = f;
  const Eigen::MatrixXd& x = FloorPoints();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(kN);
  const auto start = std::chrono::steady_clock::now();
  for (Eigen::Index j = 0; j < x.cols(); j += 2) {
    const double fp = obj.Evaluate(x.col(j), {});
    const double fm = obj.Evaluate(x.col(j + 1), {});
    g.noalias() += (fp - fm) * x.col(j);
  }
  benchmark::DoNotOptimize(g.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Collects run-time / floor-time ratios measured side by side: each run right after a floor run, so that
/// both see the same state of a shared machine (whose memory bandwidth varied by 30% within minutes).
class SideBySide {
 public:
  /// Runs the floor, then times run() (which returns its own seconds); returns those seconds.
  template <typename Run>
  double Measure(Run&& run) {
    const double floor = RunFloor();
    const double t = run();
    ratios_.push_back(t / floor);
    return t;
  }
  /// Returns the median ratio so far.
  double median() const {
    std::vector<double> r = ratios_;
    std::sort(r.begin(), r.end());
    return r.empty() ? 0.0 : r[r.size() / 2];
  }

 private:
  std::vector<double> ratios_;
};

/// Returns the median of 7 floor runs, measured once per process.
inline double FloorSeconds() {
  static const double median = [] {
    std::vector<double> t;
    for (int i = 0; i < 7; ++i) t.push_back(RunFloor());
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  }();
  return median;
}

/// Sets each iteration's time of state to the seconds run() returns and returns their total.
template <class Run>
double TimeEachIteration(benchmark::State& state, Run run) {
  double total = 0;
  for (auto _ : state) {
    const double t = run();
    state.SetIterationTime(t);
    total += t;
  }
  return total;
}

}  // namespace sges_bench
