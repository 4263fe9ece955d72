// The paper's black-box setting on Sphere (n = 1000, P = 50, 1e5 evaluations) for Vanilla ES and SGES,
// each as a ratio to the function-evaluation floor; plus the pieces that make up the difference.
//
//   build/bench/sges_core_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// ratio_to_floor is the median of run / floor time ratios, each run timed right after a floor run
// (bench/paper_floor.h); for the floor itself, its mean over the median of 7 floor runs;
// bench/run_core_bench.sh runs it in several processes and prints the median ratios.
#include <benchmark/benchmark.h>

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "paper_floor.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/es/gradient_archive.h"
#include "sges/es/tall_product.h"
#include "sges/eval/evaluator.h"
#include "sges/eval/thread_pool.h"
#include "sges/problems/functions.h"

namespace {

using sges_bench::FloorSeconds;
using sges_bench::kIterations;
using sges_bench::kN;
using sges_bench::kPairs;
using sges_bench::kSeed;
using sges_bench::RunFloor;

// A tighter bound that no ES reaches: the same work on 50 cache-resident directions reused every
// iteration (points formed as theta +/- sigma eps in a buffer), so that memory traffic is nil.
double RunCachedFloor() {
  const sges::Sphere f(kN);
  const Eigen::MatrixXd eps =
      Eigen::Map<const Eigen::MatrixXd>(sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN))->data(), kN, kPairs);
  Eigen::VectorXd theta = sges::InitialPoint(kSeed, kN), x(kN), g(kN);
  const double sigma = 0.01 / std::sqrt(double(kN)), lr = 0.5 / kN;
  const sges::Objective& obj = f;
  const auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < kIterations; ++t) {
    g.setZero();
    for (int i = 0; i < kPairs; ++i) {
      x = theta + sigma * eps.col(i);
      const double fp = obj.Evaluate(x, {});
      x = theta - sigma * eps.col(i);
      const double fm = obj.Evaluate(x, {});
      g.noalias() += (fp - fm) / (2 * sigma * kPairs) * eps.col(i);
    }
    theta.noalias() -= lr * g;
  }
  benchmark::DoNotOptimize(theta.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_Floor(benchmark::State& state) {
  sges_bench::FloorPoints();
  const double total = sges_bench::TimeEachIteration(state, RunFloor);
  state.counters["ratio_to_floor"] = total / state.iterations() / FloorSeconds();
}

void BM_CachedFloor(benchmark::State& state) {
  const double total = sges_bench::TimeEachIteration(state, RunCachedFloor);
  state.counters["ratio_to_floor"] = total / state.iterations() / FloorSeconds();
}

template <bool kSgesRun>
void BM_PaperRun(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const sges::Sphere f(kN);
  auto table = sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN));  // built once per process, outside the timing
  sges::SgesOptions o;
  o.es.seed = kSeed;
  o.step.learning_rate = 0.5 / kN;
  sges::RunOptions run;
  double loss = 0;
  sges_bench::FloorPoints();
  sges_bench::SideBySide ratios;
  for (auto _ : state) {
    auto evaluator = sges::MakeEvaluator(threads);
    std::unique_ptr<sges::GradientEs> s =
        kSgesRun
            ? sges::MakeSges(sges::InitialPoint(kSeed, kN), o, table)
            : sges::MakeVanillaEs(sges::InitialPoint(kSeed, kN), sges::VanillaEsOptions{o.es, o.step}, table);
    state.SetIterationTime(ratios.Measure([&] {
      const auto start = std::chrono::steady_clock::now();
      loss = sges::Minimize(*s, f, *evaluator, run).final_loss;
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }));
  }
  state.counters["ratio_to_floor"] = ratios.median();
  state.counters["final_loss"] = loss;
}

void BM_NoiseTableBuild(benchmark::State& state) {
  for (auto _ : state) {
    sges::NoiseTable t(kSeed, sges::NoiseTable::kLargeSize, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(t.data());
  }
  state.counters["ns_per_entry"] =
      benchmark::Counter(static_cast<double>(sges::NoiseTable::kLargeSize) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// What a thin QR of the 1000 x 20 archive would cost per iteration, against the Gram-matrix basis used.
void BM_ThinQr(benchmark::State& state) {
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(kN, 20);
  for (auto _ : state) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(kN, 20);
    benchmark::DoNotOptimize(q.data());
  }
}

void BM_GramBasisPush(benchmark::State& state) {
  sges::GradientArchive archive(kN, 20);
  for (int i = 0; i < 20; ++i) archive.Push(Eigen::VectorXd::Random(kN));
  const Eigen::VectorXd g = Eigen::VectorXd::Random(kN);
  for (auto _ : state) {
    archive.Push(g);
    benchmark::DoNotOptimize(archive.coefficients().data());
  }
}

// The product forming ~35 subspace directions per iteration: Eigen's general product against the
// register-blocked one SGES uses.
void BM_EigenProduct(benchmark::State& state) {
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(kN, 20), w = Eigen::MatrixXd::Random(20, 35);
  Eigen::MatrixXd out(kN, 35);
  for (auto _ : state) {
    out.noalias() = g * w;
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_TallProduct(benchmark::State& state) {
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(kN, 20), w = Eigen::MatrixXd::Random(20, 35);
  Eigen::MatrixXd out(kN, 35);
  for (auto _ : state) {
    sges::MultiplyTall(g, w, out);
    benchmark::DoNotOptimize(out.data());
  }
}

// The same product at Guided ES's size: all 50 directions of an iteration.
void BM_TallProduct50(benchmark::State& state) {
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(kN, 20), w = Eigen::MatrixXd::Random(20, kPairs);
  Eigen::MatrixXd out(kN, kPairs);
  for (auto _ : state) {
    sges::MultiplyTall(g, w, out);
    benchmark::DoNotOptimize(out.data());
  }
}

// Guided ES's 50 directions sqrt(a) e + G w, e a panel-major block of the noise table at a new place each
// time (as in a run): /0 copies e, then accumulates the product; /1 does both in one pass.
void BM_TallProductAdd(benchmark::State& state) {
  const auto table = sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN));
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(kN, 20), w = Eigen::MatrixXd::Random(20, kPairs);
  Eigen::MatrixXd out(kN, kPairs);
  std::int64_t base = 0;
  for (auto _ : state) {
    base = (base + 7919 * kN) % (table->size() - kPairs * kN);
    const double* e = table->data(base);
    if (state.range(0) == 0) {
      for (int first = 0; first < kN; first += sges::kNoisePanelRows) {
        const int height = std::min(sges::kNoisePanelRows, kN - first);
        for (int j = 0; j < kPairs; ++j) {
          out.col(j).segment(first, height) =
              0.5 * Eigen::Map<const Eigen::VectorXd>(e + sges::PanelOffset(first, j, kN, kPairs), height);
        }
      }
      sges::MultiplyTall(g, w, out, /*accumulate=*/true);
    } else {
      sges::MultiplyTallAdd(g, w, e, 0.5, out);
    }
    benchmark::DoNotOptimize(out.data());
  }
}

// One call of ThreadPool::ParallelFor on 2 workers whose 2 bodies each spin for range(0) microseconds:
// the excess over range(0) is what waking the helper and waiting for it cost.
void BM_ParallelFor(benchmark::State& state) {
  sges::ThreadPool pool(2);
  const auto work = std::chrono::microseconds(state.range(0));
  for (auto _ : state) {
    pool.ParallelFor(2, [&](int, int) {
      const auto start = std::chrono::steady_clock::now();
      while (std::chrono::steady_clock::now() - start < work) {
      }
    });
  }
}

// SGES on a small, cheap problem (Rastrigin, n = 100, 2e4 evaluations, batches of about 100 us) on
// range(0) threads: where the cost of waking the pool decides whether threads pay.
void BM_SmallRastrigin(benchmark::State& state) {
  constexpr int kSmallN = 100;
  const sges::Rastrigin f(kSmallN);
  auto table = sges::NoiseTable::Shared(kSeed, sges::NoiseTable::SizeFor(kN));
  sges::SgesOptions o;
  o.es.seed = kSeed;
  o.step.learning_rate = 0.01 / kSmallN;
  sges::RunOptions run;
  run.max_evaluations = 20000;
  double loss = 0;
  for (auto _ : state) {
    auto evaluator = sges::MakeEvaluator(static_cast<int>(state.range(0)));
    auto s = sges::MakeSges(sges::InitialPoint(kSeed, kSmallN), o, table);
    const auto start = std::chrono::steady_clock::now();
    loss = sges::Minimize(*s, f, *evaluator, run).final_loss;
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  state.counters["final_loss"] = loss;
}

}  // namespace

BENCHMARK(BM_Floor)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CachedFloor)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PaperRun, false)
    ->Name("BM_VanillaEs")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PaperRun, true)
    ->Name("BM_Sges")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NoiseTableBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThinQr)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GramBasisPush)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EigenProduct)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TallProduct)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TallProduct50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TallProductAdd)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ParallelFor)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SmallRastrigin)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
