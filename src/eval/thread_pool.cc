#include "sges/eval/thread_pool.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace sges {
namespace {

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spins until done() holds or kSpinMicroseconds have passed; returns whether done() held.
template <typename Done>
bool SpinUntil(bool enabled, Done done) {
  if (done()) return true;
  if (!enabled) return false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::microseconds(ThreadPool::kSpinMicroseconds);
  for (int i = 1;; ++i) {
    CpuRelax();
    if (done()) return true;
    if (i % 64 == 0 && std::chrono::steady_clock::now() >= deadline) return false;
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  if (!IsValidThreadCount(threads)) {
    throw std::invalid_argument("ThreadPool: threads (" + std::to_string(threads) +
                                ") must be between 1 and " + std::to_string(kMaxThreads));
  }
  // With more workers than hardware threads a spinning thread takes the core a working one needs.
  const unsigned hardware = std::thread::hardware_concurrency();
  spin_ = hardware == 0 || static_cast<unsigned>(threads) <= hardware;
  for (int w = 1; w < threads; ++w) helpers_.emplace_back([this, w] { HelperLoop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ThreadPool::RunIndices(int worker) {
  for (;;) {
    // Indices are claimed without the mutex: with evaluations of a fraction of a microsecond, contending
    // for it cost more than the evaluations.
    const int index = next_.fetch_add(1, std::memory_order_relaxed);
    if (index >= count_) return;
    try {
      (*body_)(worker, index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_index_ < 0 || index < error_index_) {
        error_index_ = index;
        error_ = std::current_exception();
      }
    }
  }
}

void ThreadPool::HelperLoop(int worker) {
  std::uint64_t seen = 0;
  auto called = [&] { return stop_.load() || generation_.load() != seen; };
  for (;;) {
    const bool woke = SpinUntil(spin_, called);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!woke) {
      ++sleepers_;
      wake_.wait(lock, called);
      --sleepers_;
    }
    if (stop_.load()) return;
    seen = generation_.load();
    // Joining only while indices are left means that once the caller sees none left and no helper
    // active, under the mutex, no helper can still join this generation.
    if (next_.load(std::memory_order_relaxed) >= count_) continue;
    active_.fetch_add(1);
    lock.unlock();
    RunIndices(worker);
    active_.fetch_sub(1);
    if (caller_waiting_.load()) {
      std::lock_guard<std::mutex> relock(mutex_);
      done_.notify_all();
    }
  }
}

void ThreadPool::ParallelFor(int count, const std::function<void(int, int)>& body) {
  if (count <= 0) return;
  if (helpers_.empty()) {
    for (int i = 0; i < count; ++i) body(0, i);
    return;
  }
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    error_index_ = -1;
    error_ = nullptr;
    generation_.fetch_add(1);
    wake = sleepers_ > 0;
  }
  if (wake) wake_.notify_all();
  RunIndices(0);
  // Every index is claimed now, so only helpers already active can be running bodies.
  auto finished = [&] { return active_.load() == 0; };
  SpinUntil(spin_, finished);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!finished()) {
      caller_waiting_.store(true);
      done_.wait(lock, finished);
      caller_waiting_.store(false);
    }
    body_ = nullptr;
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace sges
