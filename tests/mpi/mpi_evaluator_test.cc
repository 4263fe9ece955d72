// MpiEvaluator under mpirun: same values and runs as the serial evaluator, side data, balance, failures.
//
// Every test is collective: all ranks run it, in the same order, and must reach the same MPI calls, so
// the tests use EXPECT (never an early ASSERT return) around collective code.
#include "sges/mpi/mpi_evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "eval/confused_objective.h"
#include "point_training.h"
#include "same_rows.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/mpi/mpi_context.h"
#include "sges/problems/functions.h"
#include "throws.h"

namespace sges::mpi {
namespace {

int WorldRank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int WorldSize() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

std::unique_ptr<GradientEs> Sphere20Sges(std::uint64_t seed) {
  SgesOptions o;
  o.es.seed = seed;
  o.es.num_directions = 10;
  o.es.sigma = 0.01;
  o.es.noise_table_size = NoiseTable::kBlockSize;
  o.sampler.subspace_dim = 4;
  o.sampler.warmup = 4;
  o.step.learning_rate = 0.05;
  return MakeSges(Eigen::VectorXd::Constant(20, 1.0), o);
}

RunResult RunSphere(Evaluator& ev) {
  auto strategy = Sphere20Sges(5);
  auto f = MakeBenchmarkFunction("sphere", 20);
  RunOptions run;
  run.max_iterations = 30;
  run.max_evaluations = 1'000'000;
  return Minimize(*strategy, *f, ev, run);
}

TEST(MpiEvaluator, ReportsRanksTimesThreadsAsConcurrency) {
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = 3});
  EXPECT_EQ(ev.concurrency(), 3 * WorldSize());
  EXPECT_EQ(ev.rank(), WorldRank());
}

TEST(MpiEvaluator, RejectsZeroThreads) {
  EXPECT_THROW(MpiEvaluator(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = 0}), std::invalid_argument);
  EXPECT_THROW(MpiEvaluator(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = kMaxThreads + 1}),
               std::invalid_argument);
}

// Every rank refuses an objective whose thread_safety() is no ThreadSafety before any message is sent.
TEST(MpiEvaluator, RefusesAThreadSafetyOutsideTheEnumOnEveryRank) {
  const testing::ConfusedObjective f(20);
  auto strategy = Sphere20Sges(5);
  const CandidateBatch& batch = strategy->Ask();
  std::vector<double> values(static_cast<size_t>(batch.size()));
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = 2});
  sges_test::ExpectRefused(
      [&] { ev.Evaluate(f, batch, values); },
      "MpiEvaluator::Evaluate: thread_safety() = 3 of objective 'confused' is not a ThreadSafety (none or "
      "const)");
  auto sphere = MakeBenchmarkFunction("sphere", 20);
  EXPECT_NO_THROW(ev.Evaluate(*sphere, batch, values));  // the evaluator is still usable
}

TEST(MpiEvaluator, SameHistoryAndIterateAsSerialForOneAndTwoThreads) {
  SerialEvaluator serial;
  const RunResult reference = RunSphere(serial);
  for (int threads : {1, 2}) {
    MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = threads});
    const RunResult r = RunSphere(ev);
    EXPECT_EQ(r.history.size(), reference.history.size()) << threads;
    for (size_t i = 0; i < std::min(r.history.size(), reference.history.size()); ++i) {
      EXPECT_TRUE(r.history[i].SameAs(reference.history[i])) << "threads " << threads << " row " << i;
    }
    EXPECT_EQ(r.final_x, reference.final_x) << threads;
    EXPECT_GT(ev.local_evaluations(), 0) << "rank " << ev.rank() << " evaluated nothing";
  }
}

// The RL objective's side data (episode results and observation statistics) reaches every rank.
TEST(MpiEvaluator, TrainerGivesTheSameRowsWeightsAndFilterAsSerial) {
  SerialEvaluator serial;
  Eigen::VectorXd w1, m1, w2, m2;
  const auto one = rl::testing::TrainOnPoint(serial, 15, &w1, &m1);
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.threads = 2});
  const auto many = rl::testing::TrainOnPoint(ev, 15, &w2, &m2);
  rl::testing::ExpectSameRows(one, many);
  EXPECT_EQ(w1, w2);
  EXPECT_EQ(m1, m2);
}

// Sleeps 10 ms for every fourth candidate and 0.2 ms for the others (50x), as uneven episodes do, and
// adds up how long this process spent in its evaluations: measured, and as the sleeps asked for (the
// nominal time, which a loaded machine's late wake-ups do not change).
class UnevenObjective final : public Objective {
 public:
  int dimension() const override { return 2; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const override {
    const auto start = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::microseconds(key.candidate % 4 == 1 ? 10'000 : 200));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    busy_ms_ += ms;
    nominal_ms_ += key.candidate % 4 == 1 ? 10.0 : 0.2;
    longest_ms_ = std::max(longest_ms_, ms);
    long_ += key.candidate % 4 == 1;
    return x.squaredNorm();
  }
  double busy_ms() const { return busy_ms_; }
  double nominal_ms() const { return nominal_ms_; }
  double longest_ms() const { return longest_ms_; }
  int long_candidates() const { return long_; }

 private:
  mutable double busy_ms_ = 0.0;  // one thread per rank in this test
  mutable double nominal_ms_ = 0.0;
  mutable double longest_ms_ = 0.0;
  mutable int long_ = 0;
};

TEST(MpiEvaluator, BalancesCandidatesOfFiftyTimesDifferentCost) {
  // 64 candidates: 16 long (10 ms, j = 1, 5, 9, ...) and 48 short (0.2 ms). Self-scheduling keeps every
  // rank busy while work remains, so on an idle machine the ranks' busy times differ by at most one
  // candidate plus the request latencies; a static round-robin split on 2 ranks would give every long
  // candidate to rank 1 (166 ms of work against 6 ms). On a loaded machine the latencies grow (a woken
  // thread may wait milliseconds for a core), so the test requires only that the long candidates are
  // shared (at least a quarter of the fair share each) and that the imbalance of the nominal work (what
  // the candidates ask for, not how late the sleeps wake up) stays under a third of it.
  const Eigen::VectorXd center = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd dir = Eigen::VectorXd::Ones(2);
  CandidateBatch batch;
  batch.center = &center;
  batch.directions = {dir.data()};
  for (int j = 0; j < 64; ++j) {
    batch.direction_of.push_back(0);
    batch.coefficient.push_back(j);
    batch.pair_of.push_back(static_cast<std::uint32_t>(j));
  }
  UnevenObjective f;
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{});
  std::vector<double> values(64);
  MPI_Barrier(MPI_COMM_WORLD);
  const auto start = std::chrono::steady_clock::now();
  ev.Evaluate(f, batch, values);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (int j = 0; j < 64; ++j) EXPECT_EQ(values[j], 2.0 * j * j) << j;
  double mine[4] = {f.busy_ms(), f.longest_ms(), static_cast<double>(f.long_candidates()), f.nominal_ms()},
         most[4], least[4], total[4];
  MPI_Allreduce(mine, most, 4, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(mine, least, 4, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(mine, total, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(total[2], 16.0);
  EXPECT_GE(least[2], 16.0 / WorldSize() / 4)
      << "long candidates per rank from " << least[2] << " to " << most[2];
  EXPECT_LE(most[3] - least[3], total[3] / 3)
      << "nominal busy times from " << least[3] << " to " << most[3] << " ms of " << total[3] << " ms";
  if (WorldRank() == 0) {
    std::printf(
        "[ balance  ] makespan %.1f ms; busy %.1f..%.1f ms per rank; long candidates %.0f..%.0f per rank; "
        "longest %.1f ms\n",
        ms, least[0], most[0], least[2], most[2], most[1]);
  }
}

// Throws on rank 1 (only) for every candidate of iteration 2.
class ThrowsOnRankOne final : public Objective {
 public:
  int dimension() const override { return 20; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const override {
    if (WorldRank() == 1 && key.iteration == 2 && key.candidate != UINT32_MAX) {
      throw std::runtime_error("boom on this rank");
    }
    return x.squaredNorm();
  }
};

TEST(MpiEvaluator, ObjectiveThrowingOnRankOneStopsEveryRankNamingRankAndIteration) {
  if (WorldSize() < 2) GTEST_SKIP() << "needs 2 ranks";
  auto strategy = Sphere20Sges(5);
  ThrowsOnRankOne f;
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{});
  RunOptions run;
  run.max_iterations = 10;
  std::string message;
  std::int64_t iteration = -1;
  try {
    Minimize(*strategy, f, ev, run);
  } catch (const RunError& e) {
    message = e.what();
    iteration = e.iteration();
  }
  EXPECT_EQ(iteration, 2);
  EXPECT_NE(message.find("rank 1, iteration 2: boom on this rank"), std::string::npos) << message;
  EXPECT_NE(message.find("at iteration 2"), std::string::npos) << message;
  // The evaluator is still usable afterwards: the next batch goes through on every rank.
  auto again = Sphere20Sges(5);
  auto sphere = MakeBenchmarkFunction("sphere", 20);
  run.max_iterations = 3;
  EXPECT_EQ(Minimize(*again, *sphere, ev, run).iterations, 3);
}

TEST(MpiEvaluator, InjectedFaultNamesTheRank) {
  const int last = WorldSize() - 1;
  auto strategy = Sphere20Sges(5);
  auto f = MakeBenchmarkFunction("sphere", 20);
  MpiEvaluator ev(MPI_COMM_WORLD,
                  MpiEvaluatorOptions{.threads = 2, .fault_rank = last, .fault_iteration = 4});
  RunOptions run;
  run.max_iterations = 10;
  std::string message;
  try {
    Minimize(*strategy, *f, ev, run);
  } catch (const RunError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("rank " + std::to_string(last) + ", iteration 4: injected fault"), std::string::npos)
      << message;
}

TEST(MpiEvaluator, DivergedReplicaIsReportedOnEveryRank) {
  if (WorldSize() < 2) GTEST_SKIP() << "needs 2 ranks";
  const Eigen::VectorXd center = Eigen::VectorXd::Constant(3, WorldRank() == 1 ? 1.0 : 0.0);
  const Eigen::VectorXd dir = Eigen::VectorXd::Ones(3);
  CandidateBatch batch;
  batch.center = &center;
  batch.directions = {dir.data()};
  batch.iteration = 7;
  for (int j = 0; j < 8; ++j) {
    batch.direction_of.push_back(0);
    batch.coefficient.push_back(j);
    batch.pair_of.push_back(static_cast<std::uint32_t>(j));
  }
  auto f = MakeBenchmarkFunction("sphere", 3);
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{});
  std::vector<double> values(8);
  std::string message;
  try {
    ev.Evaluate(*f, batch, values);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("iteration 7 rank 1"), std::string::npos) << message;
}

// One batch of m candidates of the sphere around 0 along (1, 1, 1).
struct SphereBatch {
  explicit SphereBatch(int m, std::uint64_t iteration = 0) {
    batch.center = &center;
    batch.directions = {direction.data()};
    batch.iteration = iteration;
    for (int j = 0; j < m; ++j) {
      batch.direction_of.push_back(0);
      batch.coefficient.push_back(j);
      batch.pair_of.push_back(static_cast<std::uint32_t>(j));
    }
  }
  Eigen::VectorXd center = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd direction = Eigen::VectorXd::Ones(3);
  CandidateBatch batch;
};

TEST(MpiEvaluator, StopRequestOfOneRankIsAgreedByEveryRankAfterTheSameBatch) {
  const int last = WorldSize() - 1;
  std::atomic<bool> mine{false};
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{});
  ev.set_stop_requested(&mine);
  auto f = MakeBenchmarkFunction("sphere", 3);
  SphereBatch b(6);
  std::vector<double> values(6);
  ev.Evaluate(*f, b.batch, values);
  EXPECT_FALSE(ev.agreed_stop()->load());
  if (WorldRank() == last) mine = true;
  ev.Evaluate(*f, b.batch, values);
  EXPECT_TRUE(ev.agreed_stop()->load()) << "rank " << WorldRank();
  for (int j = 0; j < 6; ++j) EXPECT_EQ(values[j], 3.0 * j * j) << j;
}

// Takes 0.6 s for candidate 1 (the first candidate of rank 1), no time for the others.
class SlowCandidateOne final : public Objective {
 public:
  int dimension() const override { return 3; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const override {
    if (key.candidate == 1) std::this_thread::sleep_for(std::chrono::milliseconds(600));
    return x.squaredNorm();
  }
};

TEST(MpiEvaluator, AfterAStopRequestARankAsBusyAsBeforeIsWaitedFor) {
  if (WorldSize() < 2) GTEST_SKIP() << "needs 2 ranks";
  std::atomic<bool> stop{false};
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.stop_grace_seconds = 0.1});
  ev.set_stop_requested(&stop);
  SlowCandidateOne f;
  SphereBatch b(2 * WorldSize());
  std::vector<double> values(b.batch.size());
  ev.Evaluate(f, b.batch, values);  // every rank learns that a candidate may take 0.6 s
  stop = true;                      // on every rank, as when the launcher forwards a SIGTERM
  std::string message;
  try {
    ev.Evaluate(f, b.batch, values);  // rank 1 is silent for 0.6 s, far beyond the 0.1 s grace
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_EQ(message, "") << "rank " << WorldRank();
  EXPECT_TRUE(ev.agreed_stop()->load());
  for (int j = 0; j < b.batch.size(); ++j) EXPECT_EQ(values[j], 3.0 * j * j) << j;
}

TEST(MpiEvaluator, AfterAStopRequestASilentRankIsNamedInsteadOfWaitedForForever) {
  if (WorldSize() < 2) GTEST_SKIP() << "needs 2 ranks";
  std::atomic<bool> stop{true};
  MpiEvaluator ev(MPI_COMM_WORLD, MpiEvaluatorOptions{.stop_grace_seconds = 0.2});
  ev.set_stop_requested(&stop);
  std::string message;
  if (WorldRank() == 1) {  // rank 0 never joins this batch, as if it had died
    auto f = MakeBenchmarkFunction("sphere", 3);
    SphereBatch b(6, 9);
    std::vector<double> values(6);
    try {
      ev.Evaluate(*f, b.batch, values);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("during iteration 9, and rank 0 did not answer"), std::string::npos) << message;
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace
}  // namespace sges::mpi

// Runs the tests on every rank; only rank 0 prints, and the exit status is non-zero if any rank failed.
int main(int argc, char** argv) {
  sges::mpi::MpiContext mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (mpi.rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (failed && mpi.rank() != 0) std::fprintf(stderr, "rank %d: some tests failed\n", mpi.rank());
  return any;
}
