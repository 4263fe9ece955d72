#include "sges/mpi/mpi_evaluator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include "sges/eval/thread_pool.h"
#include "sges/mpi/error.h"

namespace sges::mpi {
namespace {

// Message tags on the evaluator's own communicator.
constexpr int kTagWork = 1;   // worker -> rank 0: header, then optionally one result
constexpr int kTagReply = 2;  // rank 0 -> worker: the next candidate, or -1

// Header of a worker's message (doubles): kind, first candidate and count of the results that follow,
// fingerprint high and low 32 bits, stop request, seconds per candidate of those results.
constexpr int kHeader = 7;
enum Kind { kRequest = 0, kResultAndRequest = 1, kResultOnly = 2 };

// A reply (ints): first candidate and count of the next chunk; count 0 means there is no more work.
constexpr int kReply = 2;

// Chunks last about this long, judged from the worker's last candidates: a candidate that takes longer
// goes alone, which keeps the ranks within one candidate of each other; cheap candidates go in chunks
// (at most remaining / (2 x workers), guided self-scheduling) so that round trips do not dominate.
constexpr double kChunkSeconds = 0.5e-3;

// A result slot (doubles): value, status (-1: ok; otherwise the rank whose evaluation threw), side data.
constexpr int kSlotHeader = 2;
constexpr double kOk = -1.0;

// The broadcast table ends with the rank whose replica diverged (-1: none), the agreed stop request and
// the seconds of the slowest candidate rank 0 has seen or been told of (for every rank's stop grace).
constexpr int kTrailer = 3;

using Clock = std::chrono::steady_clock;

std::uint64_t Mix(std::uint64_t h, std::uint64_t word) {
  h ^= word + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdULL;
}

std::uint64_t Bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof(u));
  return u;
}

// A cheap fingerprint of what a replica asks: center, coefficients, pairs and samples of each direction.
std::uint64_t Fingerprint(const CandidateBatch& batch, int side) {
  std::uint64_t h = Mix(Mix(Mix(0, batch.iteration), static_cast<std::uint64_t>(batch.size())),
                        static_cast<std::uint64_t>(side));
  const Eigen::Index n = batch.center->size();
  for (Eigen::Index i = 0; i < n; ++i) h = Mix(h, Bits((*batch.center)[i]));
  for (int j = 0; j < batch.size(); ++j) {
    h = Mix(h, Bits(batch.coefficient[j]));
    h = Mix(h, (static_cast<std::uint64_t>(batch.direction_of[j]) << 32) | batch.pair_of[j]);
  }
  for (const double* d : batch.directions) {
    if (n == 0) break;
    h = Mix(Mix(Mix(h, Bits(d[0])), Bits(d[n / 2])), Bits(d[n - 1]));
  }
  return h;
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", s);
  return text;
}

std::string RankList(const std::vector<int>& ranks) {
  std::string out;
  for (int r : ranks) out += (out.empty() ? "" : ", ") + std::to_string(r);
  return out.empty() ? "?" : out;
}

// Polls first, then sleeps in short, growing naps, so that a waiting thread answers within about 0.1 ms
// without taking a core from the evaluating workers.
class Backoff {
 public:
  void Wait() {
    if (++idle_ < 200) return;
    std::this_thread::sleep_for(std::chrono::microseconds(std::min(100, 5 + (idle_ - 200))));
  }

 private:
  int idle_ = 0;
};

}  // namespace

bool MpiEvaluatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!IsValidThreadCount(threads)) {
    return fail("threads = " + std::to_string(threads) + " must be between 1 and " +
                std::to_string(kMaxThreads));
  }
  if (!(stop_grace_seconds >= 0.0)) {
    return fail("stop_grace_seconds = " + std::to_string(stop_grace_seconds) + " must be >= 0");
  }
  return true;
}

struct MpiEvaluator::Shared {
  const Objective* f = nullptr;
  const CandidateBatch* batch = nullptr;
  int m = 0;       // candidates
  int side = 0;    // side doubles per candidate
  int stride = 0;  // doubles per result slot
  bool needs_clones = false;
  bool fault = false;
  std::uint64_t fingerprint = 0;
  std::atomic<int> next{0};       // rank 0: the next candidate nobody has taken
  std::atomic<int> evaluated{0};  // candidates evaluated on this rank
  std::mutex mpi_mutex;           // other ranks: serialises the workers' MPI calls
  bool rank_done = false;         // other ranks: rank 0 has no more work (under mpi_mutex)
  std::mutex error_mutex;
  std::vector<std::pair<int, std::string>> errors;  // this rank's failures: candidate, message
  int diverged_rank = -1;                           // rank 0: the first rank whose fingerprint differed
  bool any_stop = false;                            // rank 0: some other rank asked to stop
};

MpiEvaluator::MpiEvaluator(MPI_Comm comm, const MpiEvaluatorOptions& options)
    : options_(options), threads_(options.threads), pool_(std::max(1, options.threads)) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("MpiEvaluatorOptions: " + why);
  Check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  Check(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  Check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  points_.resize(static_cast<size_t>(threads_));
  messages_.resize(static_cast<size_t>(threads_));
}

MpiEvaluator::~MpiEvaluator() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void MpiEvaluator::ResetClones() {
  clones_.clear();
  cloned_from_ = nullptr;
}

void MpiEvaluator::PrepareClones(const Objective& f) {
  if (cloned_from_ == &f) return;
  clones_.clear();
  for (int w = 0; w < threads_; ++w) {
    std::unique_ptr<Objective> c = f.Clone();
    if (!c) throw std::logic_error("Objective '" + f.name() + "' is not thread-safe and returned no Clone()");
    clones_.push_back(std::move(c));
  }
  cloned_from_ = &f;
}

void MpiEvaluator::EvaluateInto(Shared& s, int worker, int j, double* slot) {
  const Objective& g = s.needs_clones ? *clones_[static_cast<size_t>(worker)] : *s.f;
  Eigen::VectorXd& point = points_[static_cast<size_t>(worker)];
  bool failed = true;
  std::string error = "unknown exception";
  const auto start = Clock::now();
  try {
    if (s.fault) {
      throw std::runtime_error("injected fault (MpiEvaluatorOptions::fault_rank = " + std::to_string(rank_) +
                               ")");
    }
    s.batch->Point(j, point);
    slot[0] = g.Evaluate(point, s.batch->key(j));
    if (s.side > 0) g.PackSide(j, slot + kSlotHeader);
    slot[1] = kOk;
    failed = false;
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
  }
  NoteCandidateSeconds(std::chrono::duration<double>(Clock::now() - start).count());
  if (failed) {
    slot[0] = std::numeric_limits<double>::quiet_NaN();
    slot[1] = rank_;
    std::fill(slot + kSlotHeader, slot + s.stride, 0.0);
    std::lock_guard<std::mutex> lock(s.error_mutex);
    s.errors.emplace_back(j, std::move(error));
  }
  s.evaluated.fetch_add(1, std::memory_order_relaxed);
}

void MpiEvaluator::NoteCandidateSeconds(double seconds) {
  double longest = longest_candidate_seconds_.load(std::memory_order_relaxed);
  while (seconds > longest && !longest_candidate_seconds_.compare_exchange_weak(longest, seconds)) {
  }
}

void MpiEvaluator::LocalWorker(Shared& s, int worker, int loop) {
  for (int j = loop; j < s.m; j = s.next.fetch_add(1)) {
    EvaluateInto(s, worker, j, &table_[static_cast<size_t>(j) * s.stride]);
  }
}

void MpiEvaluator::Wait(const Shared& s, MPI_Request* request, MPI_Status* status,
                        const std::string& whom) const {
  Backoff backoff;
  bool stopping = false;
  Clock::time_point since;
  // A rank that is alive answers within about one candidate's time; one that stays silent much longer has
  // died (and the launcher is tearing the job down), so that this rank can report where it stopped.
  auto grace = [&] { return options_.stop_grace_seconds + 2.0 * longest_candidate_seconds_.load(); };
  for (int done = 0;;) {
    Check(MPI_Test(request, &done, status), "MPI_Test");
    if (done) return;
    if (StopRequested()) {
      if (!stopping) {
        stopping = true;
        since = Clock::now();
      } else if (const double limit = grace();
                 std::chrono::duration<double>(Clock::now() - since).count() > limit) {
        throw std::runtime_error("stop requested on rank " + std::to_string(rank_) + " during iteration " +
                                 std::to_string(s.batch->iteration) + ", and " + whom +
                                 " did not answer within " + Seconds(limit) + " (did it die?)");
      }
    }
    backoff.Wait();
  }
}

void MpiEvaluator::RemoteWorker(Shared& s, int worker, int loop) {
  std::vector<double>& msg = messages_[static_cast<size_t>(worker)];
  msg[3] = static_cast<double>(s.fingerprint >> 32);
  msg[4] = static_cast<double>(s.fingerprint & 0xffffffffULL);
  int first = rank_ * threads_ + loop, count = first < s.m ? 1 : 0;
  for (;;) {
    const auto start = Clock::now();
    for (int i = 0; i < count; ++i) {
      EvaluateInto(s, worker, first + i, msg.data() + kHeader + static_cast<size_t>(i) * s.stride);
    }
    msg[6] = count > 0 ? std::chrono::duration<double>(Clock::now() - start).count() / count : 0.0;
    int reply[kReply] = {0, 0};
    {
      std::lock_guard<std::mutex> lock(s.mpi_mutex);
      if (s.rank_done && count == 0) return;
      msg[0] = s.rank_done ? kResultOnly : count > 0 ? kResultAndRequest : kRequest;
      msg[1] = first;
      msg[2] = count;
      msg[5] = StopRequested() ? 1.0 : 0.0;
      MPI_Request request;
      MPI_Status status;
      Check(MPI_Isend(msg.data(), kHeader + count * s.stride, MPI_DOUBLE, 0, kTagWork, comm_, &request),
            "MPI_Isend");
      Wait(s, &request, &status, "rank 0");
      if (s.rank_done) return;
      Check(MPI_Irecv(reply, kReply, MPI_INT, 0, kTagReply, comm_, &request), "MPI_Irecv");
      Wait(s, &request, &status, "rank 0");
      if (reply[1] == 0) {
        s.rank_done = true;
        return;
      }
    }
    first = reply[0];
    count = reply[1];
  }
}

int MpiEvaluator::MaxChunk(const Shared& s) const { return std::max(1, s.m / (2 * size_ * threads_)); }

void MpiEvaluator::Dispatch(Shared& s) {
#if defined(__linux__)
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);  // naps of a few microseconds, not the default 50
#endif
  const int max_chunk = MaxChunk(s);
  const int full = kHeader + max_chunk * s.stride;
  std::vector<double> in(static_cast<size_t>(full));
  // Per rank: candidates handed out whose results have not arrived (starting with the static first
  // round), and whether the rank may still ask for work.
  std::vector<int> pending(static_cast<size_t>(size_), 0);
  std::vector<char> open(static_cast<size_t>(size_), 1);
  open[0] = 0;
  int open_ranks = size_ - 1, outstanding = 0;
  for (int r = 1; r < size_; ++r) {
    pending[static_cast<size_t>(r)] = std::clamp(s.m - r * threads_, 0, threads_);
    outstanding += pending[static_cast<size_t>(r)];
  }
  while (open_ranks > 0 || outstanding > 0) {
    MPI_Request request;
    MPI_Status status;
    Check(MPI_Irecv(in.data(), full, MPI_DOUBLE, MPI_ANY_SOURCE, kTagWork, comm_, &request), "MPI_Irecv");
    std::vector<int> waiting;
    for (int r = 1; r < size_; ++r) {
      if (open[static_cast<size_t>(r)] || pending[static_cast<size_t>(r)] > 0) waiting.push_back(r);
    }
    Wait(s, &request, &status, (waiting.size() == 1 ? "rank " : "ranks ") + RankList(waiting));
    int count = 0;
    Check(MPI_Get_count(&status, MPI_DOUBLE, &count), "MPI_Get_count");
    const int source = status.MPI_SOURCE;
    const std::uint64_t fingerprint =
        (static_cast<std::uint64_t>(in[3]) << 32) | static_cast<std::uint64_t>(in[4]);
    const int kind = static_cast<int>(in[0]);
    if (fingerprint != s.fingerprint && s.diverged_rank < 0) s.diverged_rank = source;
    if (in[5] != 0.0) s.any_stop = true;
    if (kind != kRequest) {
      NoteCandidateSeconds(in[6]);
      const int first = static_cast<int>(in[1]), results = static_cast<int>(in[2]);
      if (first < 0 || results < 1 || first + results > s.m || count != kHeader + results * s.stride) {
        throw std::runtime_error("MpiEvaluator: rank " + std::to_string(source) + " sent " +
                                 std::to_string(results) + " results from candidate " +
                                 std::to_string(first) + " of " + std::to_string(s.m) + " in " +
                                 std::to_string(count) + " doubles");
      }
      std::copy(in.begin() + kHeader, in.begin() + count,
                table_.begin() + static_cast<std::ptrdiff_t>(first) * s.stride);
      pending[static_cast<size_t>(source)] -= results;
      outstanding -= results;
    }
    if (kind != kResultOnly) {
      // About kChunkSeconds of work at the rate the worker reported, within the guided bound.
      const double per_candidate = in[6];
      int chunk = std::max(1, (s.m - s.next.load()) / (2 * size_ * threads_));
      if (per_candidate > 0.0) {
        chunk = std::min(chunk, std::max(1, static_cast<int>(kChunkSeconds / per_candidate)));
      }
      chunk = std::min(chunk, max_chunk);
      const int next = s.next.fetch_add(chunk);
      int reply[kReply] = {next, std::clamp(s.m - next, 0, chunk)};
      if (reply[1] > 0) {
        pending[static_cast<size_t>(source)] += reply[1];
        outstanding += reply[1];
      } else {
        open[static_cast<size_t>(source)] = 0;
        --open_ranks;
      }
      Check(MPI_Send(reply, kReply, MPI_INT, source, kTagReply, comm_), "MPI_Send");
    }
  }
}

void MpiEvaluator::Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) {
  CheckValuesSize(batch, values, "MpiEvaluator::Evaluate");
  const int m = batch.size();
  if (m == 0) return;
  Shared s;
  s.f = &f;
  s.batch = &batch;
  s.m = m;
  s.side = size_ > 1 ? f.side_size() : 0;
  s.stride = kSlotHeader + s.side;
  if (static_cast<double>(m) * s.stride + kTrailer > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("MpiEvaluator: batch of " + std::to_string(m) + " candidates with " +
                                std::to_string(s.side) + " side doubles each is too large for one broadcast");
  }
  s.needs_clones = CheckedThreadSafety(f, "MpiEvaluator::Evaluate") == ThreadSafety::kNone && threads_ > 1;
  if (s.needs_clones) PrepareClones(f);
  s.fault =
      options_.fault_rank == rank_ && static_cast<std::int64_t>(batch.iteration) == options_.fault_iteration;
  if (size_ > 1 && options_.check_replicas) s.fingerprint = Fingerprint(batch, s.side);
  s.next.store(size_ * threads_);
  for (Eigen::VectorXd& p : points_) p.resize(batch.dimension());
  const size_t table_size = static_cast<size_t>(m) * s.stride;
  table_.assign(table_size + kTrailer, 0.0);

  if (rank_ == 0) {
    std::exception_ptr dispatch_error;
    std::thread dispatcher;
    if (size_ > 1) {
      dispatcher = std::thread([&] {
        try {
          Dispatch(s);
        } catch (...) {
          dispatch_error = std::current_exception();
        }
      });
    }
    try {
      pool_.ParallelFor(threads_, [&](int worker, int loop) { LocalWorker(s, worker, loop); });
    } catch (...) {
      if (dispatcher.joinable()) dispatcher.join();
      throw;
    }
    if (dispatcher.joinable()) dispatcher.join();
    if (dispatch_error) std::rethrow_exception(dispatch_error);
    table_[table_size] = s.diverged_rank;
    table_[table_size + 1] = s.any_stop || StopRequested() ? 1.0 : 0.0;
    table_[table_size + 2] = longest_candidate_seconds_.load();
  } else {
    for (std::vector<double>& msg : messages_) {
      msg.assign(static_cast<size_t>(kHeader + MaxChunk(s) * s.stride), 0.0);
    }
    pool_.ParallelFor(threads_, [&](int worker, int loop) { RemoteWorker(s, worker, loop); });
  }
  local_evaluations_ += s.evaluated.load();
  if (size_ > 1) {
    MPI_Request request;
    MPI_Status status;
    Check(MPI_Ibcast(table_.data(), static_cast<int>(table_.size()), MPI_DOUBLE, 0, comm_, &request),
          "MPI_Ibcast");
    Wait(s, &request, &status, rank_ == 0 ? "some rank (broadcast)" : "rank 0 (broadcast)");
  }
  if (table_[table_size + 1] != 0.0) agreed_stop_.store(true);
  NoteCandidateSeconds(table_[table_size + 2]);
  Finish(s, values);
}

void MpiEvaluator::Finish(Shared& s, std::span<double> values) {
  const size_t table_size = static_cast<size_t>(s.m) * s.stride;
  const int diverged = static_cast<int>(table_[table_size]);
  if (diverged >= 0) {
    throw std::runtime_error(
        "MpiEvaluator: at iteration " + std::to_string(s.batch->iteration) + " rank " +
        std::to_string(diverged) +
        " asked for other candidates than rank 0: its strategy replica diverged (every rank "
        "needs the same binary, options and seed)");
  }
  for (int j = 0; j < s.m; ++j) {
    const double status = table_[static_cast<size_t>(j) * s.stride + 1];
    if (status == kOk) continue;
    const int root = static_cast<int>(status);
    std::string message;
    if (root == rank_) {
      message = "unknown exception";
      for (const auto& [candidate, text] : s.errors) {
        if (candidate == j) message = text;
      }
    }
    if (size_ > 1) {
      int length = static_cast<int>(message.size());
      Check(MPI_Bcast(&length, 1, MPI_INT, root, comm_), "MPI_Bcast (error length)");
      message.resize(static_cast<size_t>(length));
      Check(MPI_Bcast(message.data(), length, MPI_CHAR, root, comm_), "MPI_Bcast (error message)");
    }
    throw CandidateError(j, "rank " + std::to_string(root) + ", iteration " +
                                std::to_string(s.batch->iteration) + ": " + message);
  }
  for (int j = 0; j < s.m; ++j) {
    const double* slot = &table_[static_cast<size_t>(j) * s.stride];
    values[j] = slot[0];
    if (s.side > 0) s.f->UnpackSide(j, slot + kSlotHeader);
  }
}

}  // namespace sges::mpi
