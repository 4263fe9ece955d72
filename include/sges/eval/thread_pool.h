// A persistent pool of worker threads that runs index loops with dynamic scheduling.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sges {

/// The most workers a pool may have: above the 768 hardware threads of today's largest two-socket servers,
/// below counts that only thrash (1024 threads take 0.46 s to start on 2 cores, 1e5 took minutes).
inline constexpr int kMaxThreads = 4096;
/// Returns whether a pool, evaluator or process may be given this many threads (1 to kMaxThreads).
inline constexpr bool IsValidThreadCount(int threads) { return threads >= 1 && threads <= kMaxThreads; }

/// Runs body(worker, index) for index in [0, count) on threads that live as long as the pool.
///
/// The calling thread takes part as worker 0. Indices are handed out one at a time, so uneven work
/// (episodes of different lengths) balances itself. If bodies throw, the exception of the lowest
/// index is rethrown once every index has finished. Between calls the helpers, and the caller waiting for
/// them, spin for up to kSpinMicroseconds before they block: waking a helper and then the caller through the
/// kernel cost 15-25 us per call here, more than a whole loop of cheap bodies (docs/performance.md, "Handing
/// a batch to the pool").
class ThreadPool {
 public:
  /// How long an idle helper (or a caller waiting for helpers) spins before it blocks, in microseconds.
  static constexpr int kSpinMicroseconds = 200;

  /// Starts threads - 1 helper threads (1 <= threads <= kMaxThreads).
  explicit ThreadPool(int threads);
  /// Joins the helper threads.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Returns the number of workers, the calling thread included.
  int size() const { return static_cast<int>(helpers_.size()) + 1; }
  /// Runs body for every index and returns when all are done.
  void ParallelFor(int count, const std::function<void(int worker, int index)>& body);

 private:
  void HelperLoop(int worker);
  void RunIndices(int worker);

  std::vector<std::thread> helpers_;
  bool spin_ = true;  // false when there are more workers than hardware threads
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  // Written under mutex_ before generation_ moves on, read by the workers of that generation.
  const std::function<void(int, int)>* body_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  // Helpers join a generation under mutex_, and only while indices are left.
  std::atomic<int> active_{0};
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> caller_waiting_{false};
  int sleepers_ = 0;  // helpers blocked on wake_, under mutex_
  int error_index_ = -1;
  std::exception_ptr error_;
};

}  // namespace sges
