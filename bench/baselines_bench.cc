// The paper's black-box setting on Sphere (n = 1000, P = 50, k = 20, 1e5 evaluations, seed 2016, the
// library's defaults) for the baselines Guided ES and ASEBO, against the function-evaluation floor and
// against SGES in the same process.
//
//   build/bench/sges_baselines_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Counters: ratio_to_floor = median of run / floor time ratios, each run timed right after a run of the
// core benchmark's floor (bench/paper_floor.h); ratio_to_sges = mean run time / median
// SGES time (each median of 5 runs taken once per process); final_loss; iterations; directions = the mean
// number of directions per iteration (ASEBO chooses its own). Aggregates: mean, median, stddev, cv and
// min (the least disturbed by other load on a shared machine).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "paper_floor.h"
#include "sges/core/rng.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/es/guided_sampler.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace {

using sges_bench::FloorSeconds;
using sges_bench::kN;
using sges_bench::kPairs;
using sges_bench::kSeed;
using sges_bench::RunFloor;

std::shared_ptr<const sges::NoiseTable> Table() {
  static const auto table = sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN));  // built once, outside every timing
  return table;
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// One full run of a strategy from the seed's starting point, as `sges run` does it (loss recorded).
struct RunStats {
  double seconds = 0, final_loss = 0, directions = 0;
  std::int64_t iterations = 0;
};
RunStats RunOnce(const std::function<std::unique_ptr<sges::GradientEs>()>& make) {
  const sges::Sphere f(kN);
  sges::SerialEvaluator evaluator;
  auto s = make();
  const auto start = std::chrono::steady_clock::now();
  const sges::RunResult r = sges::Minimize(*s, f, evaluator, sges::RunOptions{});
  RunStats stats;
  stats.seconds = Seconds(start);
  stats.final_loss = r.final_loss;
  stats.iterations = r.iterations;
  stats.directions = r.iterations > 0 ? r.evaluations / 2.0 / r.iterations : 0.0;
  return stats;
}

sges::StepOptions Step() {
  sges::StepOptions step;
  step.learning_rate = 0.5 / kN;
  return step;
}

sges::GradientEsOptions Es() {
  sges::GradientEsOptions es;
  es.seed = kSeed;
  es.num_directions = kPairs;
  return es;
}

std::unique_ptr<sges::GradientEs> MakeSges() {
  return sges::MakeSges(sges::InitialPoint(kSeed, kN), sges::SgesOptions{Es(), {}, Step()}, Table());
}

std::unique_ptr<sges::GradientEs> MakeGuided() {
  return sges::MakeGuidedEs(sges::InitialPoint(kSeed, kN), sges::GuidedEsOptions{Es(), {}, Step()}, Table());
}

template <sges::AseboRatio kRatio, sges::AseboComplement kComplement>
std::unique_ptr<sges::GradientEs> MakeAsebo() {
  sges::AseboOptions o{Es(), {}, Step()};
  o.sampler.ratio = kRatio;
  o.sampler.complement = kComplement;
  return sges::MakeAsebo(sges::InitialPoint(kSeed, kN), o, Table());
}

double SgesSeconds() {
  static const double median = [] {
    std::vector<double> t;
    for (int i = 0; i < 5; ++i) t.push_back(RunOnce(MakeSges).seconds);
    return Median(t);
  }();
  return median;
}

void Report(benchmark::State& state, double total, double ratio_to_floor, const RunStats& last) {
  const double mean = total / static_cast<double>(state.iterations());
  state.counters["ratio_to_floor"] = ratio_to_floor;
  state.counters["ratio_to_sges"] = mean / SgesSeconds();
  state.counters["final_loss"] = last.final_loss;
  state.counters["iterations"] = static_cast<double>(last.iterations);
  state.counters["directions"] = last.directions;
}

void BM_Floor(benchmark::State& state) {
  sges_bench::FloorPoints();
  const double total = sges_bench::TimeEachIteration(state, RunFloor);
  Report(state, total, total / static_cast<double>(state.iterations()) / FloorSeconds(), RunStats{});
}

template <std::unique_ptr<sges::GradientEs> (*kMake)()>
void BM_Run(benchmark::State& state) {
  sges_bench::FloorPoints();
  sges_bench::SideBySide ratios;
  RunStats last;
  const double total = sges_bench::TimeEachIteration(state, [&] {
    return ratios.Measure([&] {
      last = RunOnce(kMake);
      return last.seconds;
    });
  });
  Report(state, total, ratios.median(), last);
}

// One iteration's directions of the paper's Guided ES (P = 50, k = 20, a full archive of random estimates),
// without any evaluation: the part of a Guided ES iteration the floor does not have.
void BM_GuidedSample(benchmark::State& state) {
  sges::GuidedSampler sampler(kN, sges::GuidedOptions{});
  Eigen::VectorXd g(kN);
  sges::Rng rng(kSeed, sges::RngDomain::kDirection, 0, 0);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < kN; ++j) g[j] = rng.Normal();
    sges::SamplerFeedback feedback;
    feedback.iteration = i;
    feedback.estimate = &g;
    sampler.Observe(feedback);
  }
  sges::DirectionSet dirs;
  sges::SampleRequest request;
  request.seed = kSeed;
  request.count = kPairs;
  request.table = Table().get();
  for (auto _ : state) {
    dirs.Clear();
    sampler.Sample(request, &dirs);
    benchmark::DoNotOptimize(dirs.buffer.data());
    ++request.stream;
  }
}

// The minimum over repetitions is the least disturbed by other processes on a shared machine.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_Floor)->UseManualTime()->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);
BENCHMARK_TEMPLATE(BM_Run, MakeSges)
    ->Name("BM_Sges")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);
BENCHMARK_TEMPLATE(BM_Run, MakeGuided)
    ->Name("BM_GuidedEs")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);
BENCHMARK(BM_GuidedSample)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Run, MakeAsebo<sges::AseboRatio::kInOverOut, sges::AseboComplement::kFullSpace>)
    ->Name("BM_Asebo")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);
BENCHMARK_TEMPLATE(BM_Run, MakeAsebo<sges::AseboRatio::kOutOverIn, sges::AseboComplement::kFullSpace>)
    ->Name("BM_Asebo_OutOverIn")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);
BENCHMARK_TEMPLATE(BM_Run, MakeAsebo<sges::AseboRatio::kOutOverIn, sges::AseboComplement::kHistory>)
    ->Name("BM_Asebo_OutOverIn_History")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

}  // namespace

BENCHMARK_MAIN();
