#include "sges/eval/evaluator.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

namespace sges {
namespace {

double EvaluateOne(const Objective& f, const CandidateBatch& batch, int j, Eigen::VectorXd& point) {
  batch.Point(j, point);
  try {
    return f.Evaluate(point, batch.key(j));
  } catch (const std::exception& e) {
    throw CandidateError(j, e.what());
  } catch (...) {
    throw CandidateError(j, "unknown exception");
  }
}

}  // namespace

void CheckValuesSize(const CandidateBatch& batch, std::span<double> values, const char* who) {
  if (values.size() != static_cast<size_t>(batch.size())) {
    throw std::invalid_argument(std::string(who) + ": got room for " + std::to_string(values.size()) +
                                " values for " + std::to_string(batch.size()) + " candidates");
  }
}

ThreadSafety CheckedThreadSafety(const Objective& f, const char* who) {
  const ThreadSafety safety = f.thread_safety();
  if (safety != ThreadSafety::kNone && safety != ThreadSafety::kConst) {
    throw std::invalid_argument(std::string(who) +
                                ": thread_safety() = " + std::to_string(static_cast<int>(safety)) +
                                " of objective '" + f.name() + "' is not a ThreadSafety (none or const)");
  }
  return safety;
}

void SerialEvaluator::Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) {
  CheckValuesSize(batch, values, "SerialEvaluator::Evaluate");
  CheckedThreadSafety(f, "SerialEvaluator::Evaluate");  // unused here, but refused as on more threads
  point_.resize(batch.dimension());
  for (int j = 0; j < batch.size(); ++j) values[j] = EvaluateOne(f, batch, j, point_);
}

ThreadPoolEvaluator::ThreadPoolEvaluator(int threads, Scheduling scheduling, Clock clock)
    : pool_(threads),
      scheduling_(scheduling),
      clock_(std::move(clock)),
      points_(static_cast<size_t>(threads)) {
  if (scheduling != Scheduling::kAdaptive && scheduling != Scheduling::kParallel) {
    throw std::invalid_argument(
        "ThreadPoolEvaluator: scheduling = " + std::to_string(static_cast<int>(scheduling)) +
        " is not a Scheduling (adaptive or parallel)");
  }
}

void ThreadPoolEvaluator::RecentTimes::Add(double seconds) {
  last_[count_ % 3] = seconds;
  ++count_;
}

double ThreadPoolEvaluator::RecentTimes::Least() const {
  return *std::min_element(last_, last_ + std::min(count_, 3));
}

bool ThreadPoolEvaluator::RunSerially(int count) {
  // A pool run of this length or more keeps the pool: waking it costs a few percent at most.
  constexpr double kClearlyParallel = 2e-3;
  if (scheduling_ == Scheduling::kParallel || pool_.size() == 1) return false;
  if (count < 2) return true;
  if (parallel_seconds_.empty() || parallel_batch_seconds_ >= kClearlyParallel) return false;
  // Until each way has three times, the ways take turns: a decision on one time each would follow a single
  // preempted or cold batch until the next re-timing.
  if (serial_seconds_.size() < 3 || parallel_seconds_.size() < 3)
    return serial_seconds_.size() < parallel_seconds_.size();
  // The pool must save at least this fraction of the time to be chosen: a smaller gain is within the noise
  // of three timings and would cost the second core for nothing (with the other core busy, a pool run of a
  // cheap batch can take nearly the serial time, the calling thread doing all the work).
  constexpr double kPoolGain = 0.2;
  const bool serial_faster = (1.0 - kPoolGain) * serial_seconds_.Least() <= parallel_seconds_.Least();
  // A move to the pool may come from a burst of interference that slowed three serial batches in a row
  // (at least 16 of 4000 test processes of 200 cheap batches made such a move, measured): the serial way is
  // then re-timed after 2, 4, 8, 16 and 32 batches and every kRetime batches after that, so a
  // wrong move costs a few batches, not kRetime. A move back to the calling thread restores the regular
  // re-timing of the pool.
  const std::int64_t batch = serial_batches_ + parallel_batches_;
  if (serial_faster != preferred_serial_) {
    retime_gap_ = serial_faster ? kRetime : 2;
    retime_at_ = batch + retime_gap_;
  }
  preferred_serial_ = serial_faster;
  if (batch < retime_at_) return serial_faster;
  retime_gap_ = std::min(2 * retime_gap_, kRetime);
  retime_at_ = batch + retime_gap_;
  return !serial_faster;
}

void ThreadPoolEvaluator::Evaluate(const Objective& f, const CandidateBatch& batch,
                                   std::span<double> values) {
  CheckValuesSize(batch, values, "ThreadPoolEvaluator::Evaluate");
  const int workers = pool_.size();
  for (Eigen::VectorXd& p : points_) p.resize(batch.dimension());
  const bool needs_clones =
      CheckedThreadSafety(f, "ThreadPoolEvaluator::Evaluate") == ThreadSafety::kNone && workers > 1;
  if (needs_clones && cloned_from_ != &f) {
    clones_.clear();
    for (int w = 0; w < workers; ++w) {
      std::unique_ptr<Objective> c = f.Clone();
      if (!c)
        throw std::logic_error("Objective '" + f.name() + "' is not thread-safe and returned no Clone()");
      clones_.push_back(std::move(c));
    }
    cloned_from_ = &f;
  }
  const int count = batch.size();
  if (count == 0) return;
  const auto start = std::chrono::steady_clock::now();
  const double clock_start = clock_ ? clock_() : 0.0;
  const auto seconds = [&] {
    return clock_ ? clock_() - clock_start
                  : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (RunSerially(count)) {
    const Objective& g = needs_clones ? *clones_[0] : f;
    for (int j = 0; j < count; ++j) values[j] = EvaluateOne(g, batch, j, points_[0]);
    serial_seconds_.Add(seconds() / count);
    ++serial_batches_;
    return;
  }
  pool_.ParallelFor(count, [&](int worker, int j) {
    const Objective& g = needs_clones ? *clones_[worker] : f;
    values[j] = EvaluateOne(g, batch, j, points_[worker]);
  });
  parallel_batch_seconds_ = seconds();
  parallel_seconds_.Add(parallel_batch_seconds_ / count);
  ++parallel_batches_;
}

void ThreadPoolEvaluator::ResetClones() {
  clones_.clear();
  cloned_from_ = nullptr;
}

std::unique_ptr<Evaluator> MakeEvaluator(int threads) {
  if (!IsValidThreadCount(threads)) {
    throw std::invalid_argument("threads (" + std::to_string(threads) + ") must be between 1 and " +
                                std::to_string(kMaxThreads));
  }
  if (threads == 1) return std::make_unique<SerialEvaluator>();
  return std::make_unique<ThreadPoolEvaluator>(threads);
}

}  // namespace sges
