// Evaluators compute the values of a whole candidate batch: serially, on threads, or across MPI ranks.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/candidates.h"
#include "sges/eval/thread_pool.h"
#include "sges/objective.h"

namespace sges {

/// Thrown when the objective throws on a candidate; names the candidate and keeps the original message.
class CandidateError : public std::runtime_error {
 public:
  /// Records the candidate index and the original exception's message.
  CandidateError(int candidate, const std::string& what)
      : std::runtime_error("candidate " + std::to_string(candidate) + ": " + what), candidate_(candidate) {}
  /// Returns the index of the candidate whose evaluation threw.
  int candidate() const { return candidate_; }

 private:
  int candidate_;
};

/// Computes values[j] = f(candidate j); the values never depend on how the work was scheduled.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// Evaluates every candidate of batch into values (size batch.size()); throws CandidateError.
  ///
  /// An objective that is not thread-safe is cloned once per worker on its first batch and the clones are
  /// reused until ResetClones(): between batches, change such an objective only through state its clones
  /// share, or call ResetClones() (Minimize does at the start of every run).
  virtual void Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) = 0;
  /// Returns how many evaluations may run at once.
  virtual int concurrency() const = 0;
  /// Drops the clones of the last objective, so that the next batch clones the objective it is given anew.
  virtual void ResetClones() {}
};

/// Throws std::invalid_argument unless values has one slot per candidate of batch; who names the caller.
void CheckValuesSize(const CandidateBatch& batch, std::span<double> values, const char* who);
/// Returns f.thread_safety(); throws std::invalid_argument, naming who, f and the value, if it is no
/// ThreadSafety.
ThreadSafety CheckedThreadSafety(const Objective& f, const char* who);

/// Evaluates candidates one after the other on the calling thread: the reference implementation.
class SerialEvaluator final : public Evaluator {
 public:
  void Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) override;
  int concurrency() const override { return 1; }

 private:
  Eigen::VectorXd point_;
};

/// How a ThreadPoolEvaluator spreads a batch over its threads.
enum class Scheduling {
  kAdaptive,  ///< On the pool, or on the calling thread alone when the batch is too cheap to pay for it.
  kParallel,  ///< Always on the pool.
};

/// Evaluates candidates on a persistent thread pool, one point buffer (and clone if needed) per worker.
///
/// A batch of a cheap function such as the paper's 1000-D Sphere (about 20 us) is slower on the pool even
/// though handing it over costs only 1-2 us: its directions and points pass between the cores' caches
/// (docs/performance.md, "Two threads"). With kAdaptive, a batch whose pool run took under 2 ms is timed on
/// the calling thread alone too; the two ways take turns until each has been timed three times, then batches
/// go to the pool only if the least of its last three times is at least 20% under the serial one, the other
/// way re-timed every 64 batches (sooner after a move to the pool). Values never depend on the choice.
class ThreadPoolEvaluator final : public Evaluator {
 public:
  /// A time in seconds from a fixed origin.
  using Clock = std::function<double()>;

  /// Starts a pool of threads workers (threads >= 1); throws std::invalid_argument on an unknown scheduling.
  /// kAdaptive times the batches with clock, or with std::chrono::steady_clock if it is empty; a test's
  /// clock makes the choice between the ways deterministic.
  explicit ThreadPoolEvaluator(int threads, Scheduling scheduling = Scheduling::kAdaptive, Clock clock = {});
  void Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) override;
  int concurrency() const override { return pool_.size(); }
  void ResetClones() override;
  /// Returns the pool, for callers that run other per-worker loops on the same threads.
  ThreadPool& pool() { return pool_; }
  /// Returns how many batches ran on the calling thread alone.
  std::int64_t serial_batches() const { return serial_batches_; }
  /// Returns how many batches ran on the pool.
  std::int64_t parallel_batches() const { return parallel_batches_; }

 private:
  // The least of the last three per-candidate times of one way of running: an interrupted or preempted
  // batch only ever takes longer, and with batches of a microsecond or less one in ten does (measured).
  class RecentTimes {
   public:
    void Add(double seconds);
    bool empty() const { return count_ == 0; }
    int size() const { return count_; }
    double Least() const;

   private:
    double last_[3] = {};
    int count_ = 0;
  };
  // Returns whether the next batch (of count candidates) runs on the calling thread; schedules re-timings.
  bool RunSerially(int count);
  // The way not chosen is timed again at least this often (in batches): the function's cost may change.
  static constexpr std::int64_t kRetime = 64;

  ThreadPool pool_;
  Scheduling scheduling_;
  Clock clock_;                                    // empty: std::chrono::steady_clock
  RecentTimes serial_seconds_, parallel_seconds_;  // per candidate
  double parallel_batch_seconds_ = 0.0;            // the last pool run
  std::int64_t serial_batches_ = 0;
  std::int64_t parallel_batches_ = 0;
  bool preferred_serial_ = false;      // the way the last comparison chose
  std::int64_t retime_at_ = kRetime;   // the batch at which the other way is timed next
  std::int64_t retime_gap_ = kRetime;  // the batches between the last two re-timings
  std::vector<Eigen::VectorXd> points_;
  const Objective* cloned_from_ = nullptr;
  std::vector<std::unique_ptr<Objective>> clones_;
};

/// Returns a SerialEvaluator for threads == 1 and a ThreadPoolEvaluator otherwise.
std::unique_ptr<Evaluator> MakeEvaluator(int threads);

}  // namespace sges
