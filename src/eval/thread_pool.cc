#include "sges/eval/thread_pool.h"

#include <stdexcept>
#include <string>

namespace sges {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw std::invalid_argument("ThreadPool: threads (" + std::to_string(threads) +
                                ") must be between 1 and " + std::to_string(kMaxThreads));
  }
  for (int w = 1; w < threads; ++w) helpers_.emplace_back([this, w] { HelperLoop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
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
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++active_;
    }
    RunIndices(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
    }
    done_.notify_all();
  }
}

void ThreadPool::ParallelFor(int count, const std::function<void(int, int)>& body) {
  if (count <= 0) return;
  if (helpers_.empty()) {
    for (int i = 0; i < count; ++i) body(0, i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    error_index_ = -1;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  RunIndices(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return active_ == 0 && next_.load(std::memory_order_relaxed) >= count_; });
    body_ = nullptr;
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace sges
