#include "sges/eval/evaluator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "eval/confused_objective.h"
#include "sges/problems/functions.h"
#include "throws.h"

namespace sges {
namespace {

// A batch of count candidates center + c_j d_j over fixed random directions.
struct Batch {
  Batch(int n, int count)
      : center(Eigen::VectorXd::LinSpaced(n, -1.0, 1.0)), dirs(Eigen::MatrixXd::Random(n, count)) {
    for (int j = 0; j < count; ++j) {
      batch.directions.push_back(dirs.col(j).data());
      batch.direction_of.push_back(j);
      batch.coefficient.push_back(0.1 * (j + 1));
      batch.pair_of.push_back(static_cast<std::uint32_t>(j));
    }
    batch.center = &center;
  }
  Eigen::VectorXd center;
  Eigen::MatrixXd dirs;
  CandidateBatch batch;
};

std::vector<double> Values(Evaluator& e, const Objective& f, const CandidateBatch& batch) {
  std::vector<double> v(static_cast<size_t>(batch.size()));
  e.Evaluate(f, batch, v);
  return v;
}

TEST(ThreadPoolEvaluator, ValuesAreBitIdenticalToSerialInEveryScheduling) {
  const Rastrigin f(50);
  Batch b(50, 37);
  SerialEvaluator serial;
  ThreadPoolEvaluator adaptive(3), parallel(3, Scheduling::kParallel);
  const std::vector<double> expected = Values(serial, f, b.batch);
  for (int round = 0; round < 5; ++round) {  // the adaptive one switches to serial after its first batch
    EXPECT_EQ(Values(adaptive, f, b.batch), expected) << round;
    EXPECT_EQ(Values(parallel, f, b.batch), expected) << round;
  }
  EXPECT_GT(adaptive.serial_batches(), 0);
  EXPECT_EQ(parallel.serial_batches(), 0);
  EXPECT_EQ(parallel.parallel_batches(), 5);
}

// The clock of the evaluators below: fake time that only evaluations move, so that what a batch measures
// depends on the work in it and not on the machine or what else runs on it.
class FakeClock {
 public:
  void Advance(std::int64_t nanoseconds) { nanoseconds_.fetch_add(nanoseconds); }
  double Seconds() const { return 1e-9 * static_cast<double>(nanoseconds_.load()); }
  ThreadPoolEvaluator::Clock AsClock() const {
    return [this] { return Seconds(); };
  }

 private:
  std::atomic<std::int64_t> nanoseconds_{0};
};

// A cheap objective on the fake clock: an evaluation costs 100 ns on the thread that asked for the batch
// and 300 ns on a pool helper (its point and direction must travel between the cores' caches), so a batch
// on the pool costs at least as much per candidate as on the calling thread, whoever takes its candidates.
// It records which threads evaluated.
class CheapOnTheCaller final : public Objective {
 public:
  CheapOnTheCaller(FakeClock* clock, std::thread::id caller) : clock_(clock), caller_(caller) {}
  int dimension() const override { return 10; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    const bool on_caller = std::this_thread::get_id() == caller_;
    clock_->Advance(on_caller ? 100 : 300);
    if (!on_caller) elsewhere_.fetch_add(1);
    return x.squaredNorm();
  }
  // Returns how many evaluations ran on another thread than the caller's.
  int elsewhere() const { return elsewhere_.load(); }

 private:
  FakeClock* clock_;
  std::thread::id caller_;
  mutable std::atomic<int> elsewhere_{0};
};

// Batches that the pool does not run faster run on the calling thread, but for the timings the schedule
// documented in evaluator.h asks for. With the fake clock every pool run takes 1-3 us, under the 2 ms that
// keeps the pool, and at least the serial time, so the pool is never 20% faster: batches 0-5 take turns
// (pool, serial, pool, ...) until each way has three times, then every batch runs serially but the pool's
// re-timings, every 64 batches from the first decision at batch 6 (batches 70, 134 and 198): 194 of 200
// batches run serially, and every evaluation of those on the calling thread.
TEST(ThreadPoolEvaluator, RunsCheapBatchesOnTheCallingThread) {
  FakeClock clock;
  const CheapOnTheCaller f(&clock, std::this_thread::get_id());
  Batch b(10, 10);
  ThreadPoolEvaluator e(2, Scheduling::kAdaptive, clock.AsClock());
  std::vector<int> pool_batches;
  for (int i = 0; i < 200; ++i) {
    const std::int64_t serial_before = e.serial_batches();
    const int elsewhere_before = f.elsewhere();
    Values(e, f, b.batch);
    if (e.serial_batches() > serial_before) {
      EXPECT_EQ(f.elsewhere(), elsewhere_before) << "batch " << i << " ran serially on other threads";
    } else {
      pool_batches.push_back(i);
    }
  }
  EXPECT_EQ(pool_batches, (std::vector<int>{0, 2, 4, 70, 134, 198}));
  EXPECT_EQ(e.serial_batches(), 194);
  EXPECT_EQ(e.parallel_batches(), 6);
}

// An evaluation that sleeps 1.5 ms: a batch of 4 on 2 threads takes at least 3 ms on the pool, over the
// 2 ms bound, so it is never timed serially.
class Sleepy final : public Objective {
 public:
  int dimension() const override { return 3; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    std::this_thread::sleep_for(std::chrono::microseconds(1500));
    return x.sum();
  }
};

TEST(ThreadPoolEvaluator, KeepsThePoolForExpensiveBatches) {
  const Sleepy f;
  Batch b(3, 4);
  ThreadPoolEvaluator e(2);
  for (int i = 0; i < 4; ++i) Values(e, f, b.batch);
  EXPECT_EQ(e.serial_batches(), 0);
  EXPECT_EQ(e.parallel_batches(), 4);
}

class ThrowsOn final : public Objective {
 public:
  explicit ThrowsOn(std::vector<std::uint32_t> bad) : bad_(std::move(bad)) {}
  int dimension() const override { return 4; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const override {
    for (std::uint32_t c : bad_) {
      if (key.candidate == c) throw std::runtime_error("bad candidate");
    }
    return x.squaredNorm();
  }

 private:
  std::vector<std::uint32_t> bad_;
};

TEST(ThreadPoolEvaluator, NamesTheLowestFailingCandidateSeriallyAndOnThePool) {
  const ThrowsOn f({5, 3});
  Batch b(4, 8);
  ThreadPoolEvaluator adaptive(2), parallel(2, Scheduling::kParallel);
  for (Evaluator* e : {static_cast<Evaluator*>(&adaptive), static_cast<Evaluator*>(&parallel)}) {
    for (int round = 0; round < 3; ++round) {
      try {
        Values(*e, f, b.batch);
        ADD_FAILURE() << "no exception";
      } catch (const CandidateError& error) {
        EXPECT_EQ(error.candidate(), 3);
        EXPECT_NE(std::string(error.what()).find("bad candidate"), std::string::npos);
      }
    }
  }
}

// An empty batch is no batch: it must not count, nor leave a time per candidate of 0/0 behind.
TEST(ThreadPoolEvaluator, EmptyBatchesChangeNothing) {
  const Sphere f(10);
  Batch empty(10, 0), b(10, 10);
  ThreadPoolEvaluator e(2);
  for (int i = 0; i < 5; ++i) Values(e, f, empty.batch);
  EXPECT_EQ(e.serial_batches() + e.parallel_batches(), 0);
  for (int i = 0; i < 20; ++i) Values(e, f, b.batch);
  EXPECT_GE(e.serial_batches(), 17);  // three turns on the pool among the first six, then serial
}

// Not thread-safe, so evaluators clone it per worker: f(x) = sum (x - offset)^2.
class Shifted final : public Objective {
 public:
  explicit Shifted(double offset) : offset_(offset) {}
  int dimension() const override { return 10; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    return (x.array() - offset_).square().sum();
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kNone; }
  std::unique_ptr<Objective> Clone() const override { return std::make_unique<Shifted>(offset_); }
  void set_offset(double offset) { offset_ = offset; }

 private:
  double offset_;
};

// The clones are made on an objective's first batch and kept: a changed objective at the same address is
// only seen after ResetClones (which Minimize calls at the start of each run).
TEST(ThreadPoolEvaluator, ResetClonesClonesTheObjectiveAnew) {
  Batch b(10, 8);
  SerialEvaluator serial;
  ThreadPoolEvaluator pool(2, Scheduling::kParallel);
  Shifted f(1.0);
  EXPECT_EQ(Values(pool, f, b.batch), Values(serial, f, b.batch));
  f.set_offset(-1.0);
  const std::vector<double> changed = Values(serial, f, b.batch);
  EXPECT_NE(Values(pool, f, b.batch), changed);  // the documented caching: the clones still have +1
  pool.ResetClones();
  EXPECT_EQ(Values(pool, f, b.batch), changed);
}

TEST(Evaluators, RejectValueSpansOfTheWrongSize) {
  const Sphere f(10);
  Batch b(10, 6);
  SerialEvaluator serial;
  ThreadPoolEvaluator pool(2);
  std::vector<double> storage(20, -1.0);
  for (Evaluator* e : {static_cast<Evaluator*>(&serial), static_cast<Evaluator*>(&pool)}) {
    for (size_t size : {size_t{5}, size_t{7}}) {
      try {
        e->Evaluate(f, b.batch, std::span<double>(storage.data(), size));
        ADD_FAILURE() << "no exception for " << size;
      } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("room for " + std::to_string(size) + " values for 6"),
                  std::string::npos)
            << error.what();
      }
    }
  }
  EXPECT_EQ(storage, std::vector<double>(20, -1.0));  // nothing written
}

// A scheduling cast in from an integer would silently act as kAdaptive.
TEST(ThreadPoolEvaluator, SchedulingOutsideTheEnumIsRefusedNamingTheValue) {
  sges_test::ExpectRefused([] { ThreadPoolEvaluator pool(2, static_cast<Scheduling>(6)); },
                           "ThreadPoolEvaluator: scheduling = 6 is not a Scheduling (adaptive or parallel)");
  EXPECT_NO_THROW(ThreadPoolEvaluator(2, Scheduling::kParallel));
}

// An objective whose thread_safety() is no ThreadSafety would be run concurrently without clones, as kConst.
TEST(Evaluators, RefuseAThreadSafetyOutsideTheEnum) {
  const testing::ConfusedObjective f(10);
  Batch b(10, 6);
  SerialEvaluator serial;
  ThreadPoolEvaluator pool(2);
  std::vector<double> values(6, -1.0);
  for (Evaluator* e : {static_cast<Evaluator*>(&serial), static_cast<Evaluator*>(&pool)}) {
    const std::string why = sges_test::InvalidArgumentMessage([&] { e->Evaluate(f, b.batch, values); });
    EXPECT_NE(why.find("Evaluate: thread_safety() = 3 of objective 'confused' is not a ThreadSafety (none or "
                       "const)"),
              std::string::npos)
        << why;
  }
  EXPECT_EQ(values, std::vector<double>(6, -1.0));  // nothing evaluated
}

TEST(CandidateBatch, PointRejectsAnOutputOfAnotherSize) {
  Batch b(10, 2);
  Eigen::VectorXd wrong(9), right(10);
  EXPECT_THROW(b.batch.Point(0, wrong), std::invalid_argument);
  b.batch.Point(1, right);
  EXPECT_EQ(right, b.center + 0.2 * b.dirs.col(1));
}

TEST(MakeEvaluator, ChoosesByThreadCountAndRejectsZero) {
  EXPECT_NE(dynamic_cast<SerialEvaluator*>(MakeEvaluator(1).get()), nullptr);
  EXPECT_EQ(MakeEvaluator(3)->concurrency(), 3);
  EXPECT_THROW(MakeEvaluator(0), std::invalid_argument);
  EXPECT_THROW(MakeEvaluator(kMaxThreads + 1), std::invalid_argument);
}

}  // namespace
}  // namespace sges
