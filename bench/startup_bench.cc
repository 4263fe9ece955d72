// Time to the first iteration in the library: building SGES with its defaults at n (which builds its noise
// table, sized to n unless table_entries says otherwise) plus one Ask / evaluate / Tell on Sphere, P = 50.
//
//   build/bench/sges_startup_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Arguments: n, and table entries (0: the default, NoiseTable::SizeFor(n)). bench/startup.sh adds the
// command line's wall time and peak memory.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "sges/es/factories.h"
#include "sges/problems/functions.h"

namespace {

void BM_FirstIteration(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  sges::SgesOptions o;
  o.es.seed = 2016;
  o.es.noise_table_size = state.range(1);
  const sges::Sphere f(n);
  std::vector<double> values;
  Eigen::VectorXd x(n);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    auto es = sges::MakeSges(Eigen::VectorXd::Ones(n), o);  // a new table: the last one died with its run
    const sges::CandidateBatch& batch = es->Ask();
    values.resize(batch.size());
    for (int j = 0; j < batch.size(); ++j) {
      batch.Point(j, x);
      values[j] = f.Evaluate(x, batch.key(j));
    }
    es->Tell(values);
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(end - start).count());
    state.counters["table_entries"] = static_cast<double>(es->noise_table().size());
  }
}

}  // namespace

BENCHMARK(BM_FirstIteration)
    ->ArgsProduct({{100, 200, 1000}, {0, std::int64_t{1} << 24}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
