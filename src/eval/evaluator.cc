#include "sges/eval/evaluator.h"

#include <algorithm>
#include <chrono>
#include <exception>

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

void SerialEvaluator::Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) {
  point_.resize(batch.dimension());
  for (int j = 0; j < batch.size(); ++j) values[j] = EvaluateOne(f, batch, j, point_);
}

ThreadPoolEvaluator::ThreadPoolEvaluator(int threads, Scheduling scheduling)
    : pool_(threads), scheduling_(scheduling), points_(static_cast<size_t>(threads)) {}

void ThreadPoolEvaluator::RecentTimes::Add(double seconds) {
  last_[count_ % 3] = seconds;
  ++count_;
}

double ThreadPoolEvaluator::RecentTimes::Median() const {
  if (count_ < 3) return *std::min_element(last_, last_ + count_);
  return std::max(std::min(last_[0], last_[1]), std::min(std::max(last_[0], last_[1]), last_[2]));
}

bool ThreadPoolEvaluator::RunSerially(int count) const {
  // A pool run of this length or more keeps the pool: waking it costs a few percent at most.
  constexpr double kClearlyParallel = 2e-3;
  // Every this many batches, the way not chosen is timed again (the function's cost may change).
  constexpr std::int64_t kRetime = 64;
  if (scheduling_ == Scheduling::kParallel || pool_.size() == 1) return false;
  if (count < 2) return true;
  if (parallel_seconds_.empty() || parallel_batch_seconds_ >= kClearlyParallel) return false;
  if (serial_seconds_.empty()) return true;
  const bool serial_faster = serial_seconds_.Median() <= parallel_seconds_.Median();
  const bool retime = (serial_batches_ + parallel_batches_) % kRetime == 0;
  return serial_faster != retime;
}

void ThreadPoolEvaluator::Evaluate(const Objective& f, const CandidateBatch& batch,
                                   std::span<double> values) {
  const int workers = pool_.size();
  for (Eigen::VectorXd& p : points_) p.resize(batch.dimension());
  const bool needs_clones = f.thread_safety() == ThreadSafety::kNone && workers > 1;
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
  if (RunSerially(count)) {
    const Objective& g = needs_clones ? *clones_[0] : f;
    for (int j = 0; j < count; ++j) values[j] = EvaluateOne(g, batch, j, points_[0]);
    serial_seconds_.Add(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                        count);
    ++serial_batches_;
    return;
  }
  pool_.ParallelFor(count, [&](int worker, int j) {
    const Objective& g = needs_clones ? *clones_[worker] : f;
    values[j] = EvaluateOne(g, batch, j, points_[worker]);
  });
  parallel_batch_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  parallel_seconds_.Add(parallel_batch_seconds_ / count);
  ++parallel_batches_;
}

std::unique_ptr<Evaluator> MakeEvaluator(int threads) {
  if (threads < 1) throw std::invalid_argument("threads (" + std::to_string(threads) + ") must be >= 1");
  if (threads == 1) return std::make_unique<SerialEvaluator>();
  return std::make_unique<ThreadPoolEvaluator>(threads);
}

}  // namespace sges
