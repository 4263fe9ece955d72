#include "sges/eval/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace sges {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceOnEveryCall) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3);
  for (int count : {1, 2, 7, 1000, 0, 5}) {
    std::vector<std::atomic<int>> hits(static_cast<size_t>(count));
    std::atomic<int> bad_worker{0};
    pool.ParallelFor(count, [&](int worker, int i) {
      if (worker < 0 || worker >= 3) ++bad_worker;
      ++hits[static_cast<size_t>(i)];
    });
    for (int i = 0; i < count; ++i) EXPECT_EQ(hits[static_cast<size_t>(i)].load(), 1) << count << " " << i;
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(ThreadPool, RethrowsTheLowestIndexAfterAllFinish) {
  ThreadPool pool(2);
  std::atomic<int> ran{0};
  try {
    pool.ParallelFor(50, [&](int, int i) {
      ++ran;
      if (i == 31 || i == 17) throw std::runtime_error("index " + std::to_string(i));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 17");
  }
  EXPECT_EQ(ran.load(), 50);
  // The pool stays usable after an exception.
  std::atomic<int> after{0};
  pool.ParallelFor(10, [&](int, int) { ++after; });
  EXPECT_EQ(after.load(), 10);
}

// Back-to-back calls meet helpers that are still spinning, calls after a pause meet blocked ones; both
// must run every index exactly once and return only after the last body has finished.
TEST(ThreadPool, ShortCallsRunEveryIndexWhetherHelpersSpinOrSleep) {
  for (int threads : {2, 3}) {
    ThreadPool pool(threads);
    for (int call = 0; call < 20000; ++call) {
      const int count = 1 + call % 4;
      std::atomic<int> hits{0}, sum{0};
      pool.ParallelFor(count, [&](int, int i) {
        ++hits;
        sum += i;
      });
      ASSERT_EQ(hits.load(), count) << threads << " threads, call " << call;
      ASSERT_EQ(sum.load(), count * (count - 1) / 2) << threads << " threads, call " << call;
      if (call % 2000 == 0) {
        // Longer than kSpinMicroseconds: the helpers block and must be woken.
        std::this_thread::sleep_for(std::chrono::microseconds(3 * ThreadPool::kSpinMicroseconds));
      }
    }
    // A body still running on a helper when the caller's share is done is waited for.
    std::atomic<int> finished{0};
    pool.ParallelFor(threads, [&](int, int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ++finished;
    });
    EXPECT_EQ(finished.load(), threads);
  }
}

TEST(ThreadPool, RejectsZeroThreads) { EXPECT_THROW(ThreadPool(0), std::invalid_argument); }

TEST(ThreadPool, RejectsMoreThanTheMaximum) {
  EXPECT_THROW(ThreadPool(kMaxThreads + 1), std::invalid_argument);
  EXPECT_THROW(ThreadPool(100000), std::invalid_argument);
}

}  // namespace
}  // namespace sges
