#include "parallel.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sges/config.h"
#include "sges/driver.h"
#include "signals.h"
#if SGES_HAS_MPI
#include "sges/mpi/error.h"
#include "sges/mpi/mpi_context.h"
#include "sges/mpi/mpi_evaluator.h"
#endif

namespace sges::cli {
namespace {

int rank = 0;
int ranks = 1;
int real_stderr = STDERR_FILENO;  // the launcher's stderr, also on ranks whose stderr is silenced
std::atomic<std::int64_t> current_iteration{-1};

// Writes text to the real stderr (async-signal-safe).
void Say(const std::string& text) {
  const std::string line = text + "\n";
  [[maybe_unused]] ssize_t written = write(real_stderr, line.data(), line.size());
}

#if SGES_HAS_MPI

std::unique_ptr<mpi::MpiContext> context;
MPI_Comm failure_comm = MPI_COMM_NULL;  // only for RunCommand's agreement, never mixed with other traffic
mpi::MpiEvaluator* live_evaluator = nullptr;

// Until a command installs its own handlers, SIGTERM (the launcher tearing the job down because another
// rank died) says where this rank was before it goes.
extern "C" void OnTerminate(int sig) {
  char text[160];
  int n = 0;
  auto put = [&](const char* s) {
    while (*s && n < static_cast<int>(sizeof(text)) - 1) text[n++] = *s++;
  };
  auto put_int = [&](std::int64_t v) {
    char digits[24];
    int k = 0;
    if (v < 0) {
      put("-");
      v = -v;
    }
    do {
      digits[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v > 0);
    while (k > 0 && n < static_cast<int>(sizeof(text)) - 1) text[n++] = digits[--k];
  };
  put("sges: rank ");
  put_int(rank);
  put(": terminated by signal ");
  put_int(sig);
  if (const std::int64_t iteration = current_iteration.load(); iteration >= 0) {
    put(" during iteration ");
    put_int(iteration);
  } else {
    put(" before its first batch");
  }
  put(" (another rank failed? see the launcher's message)\n");
  [[maybe_unused]] ssize_t written = write(real_stderr, text, static_cast<size_t>(n));
  _exit(128 + sig);
}

// Forwards to an MpiEvaluator and records which iteration is being evaluated, for OnTerminate.
class TrackedEvaluator final : public Evaluator {
 public:
  explicit TrackedEvaluator(std::unique_ptr<mpi::MpiEvaluator> inner) : inner_(std::move(inner)) {
    live_evaluator = inner_.get();
  }
  ~TrackedEvaluator() override {
    if (live_evaluator == inner_.get()) live_evaluator = nullptr;
  }
  void Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) override {
    current_iteration.store(static_cast<std::int64_t>(batch.iteration));
    inner_->Evaluate(f, batch, values);
  }
  int concurrency() const override { return inner_->concurrency(); }
  void ResetClones() override { inner_->ResetClones(); }

 private:
  std::unique_ptr<mpi::MpiEvaluator> inner_;
};

mpi::MpiEvaluatorOptions EvaluatorOptions(int threads) {
  mpi::MpiEvaluatorOptions options;
  options.threads = threads;
  if (const char* fault = std::getenv("SGES_MPI_FAULT")) {
    const std::string spec = fault;
    const size_t colon = spec.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no ':'");
      options.fault_rank = std::stoi(spec.substr(0, colon));
      options.fault_iteration = std::stoll(spec.substr(colon + 1));
    } catch (const std::exception&) {
      throw UsageError("SGES_MPI_FAULT: '" + spec + "' is not RANK:ITERATION");
    }
  }
  return options;
}

#endif  // SGES_HAS_MPI

}  // namespace

ParallelScope::ParallelScope(int* argc, char*** argv) {
#if SGES_HAS_MPI
  if (!mpi::MpiContext::LaunchedByLauncher()) return;
  try {
    context = std::make_unique<mpi::MpiContext>(argc, argv);
    rank = context->rank();
    ranks = context->size();
    if (ranks > 1) mpi::Check(MPI_Comm_dup(MPI_COMM_WORLD, &failure_comm), "MPI_Comm_dup");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sges: cannot start MPI: %s\n", e.what());
    std::exit(1);
  }
  if (ranks == 1) return;
  struct sigaction action {};
  action.sa_handler = OnTerminate;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  if (rank != 0) {
    std::fflush(stdout);
    std::fflush(stderr);
    real_stderr = dup(STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      close(null);
    }
  }
#else
  (void)argc;
  (void)argv;
#endif
}

ParallelScope::~ParallelScope() {
#if SGES_HAS_MPI
  // The command is over: a launcher that tears the job down now (another rank exited first with a non-zero
  // status) gets this rank's own status, not OnTerminate's misleading "terminated ... another rank failed?".
  if (ranks > 1) std::signal(SIGTERM, SIG_IGN);
  if (failure_comm != MPI_COMM_NULL) MPI_Comm_free(&failure_comm);
  context.reset();
#endif
}

int NumRanks() { return ranks; }

bool IsOutputRank() { return rank == 0; }

void CheckThreadsFlag(int threads, bool zero_is_every_core) {
  if (zero_is_every_core && threads == 0) return;
  if (!IsValidThreadCount(threads)) {
    throw UsageError("--threads: " + std::to_string(threads) + " must be between 1 and " +
                     std::to_string(kMaxThreads) + (zero_is_every_core ? " (0: every core)" : ""));
  }
}

std::unique_ptr<Evaluator> MakeRunEvaluator(int threads) {
#if SGES_HAS_MPI
  if (ranks > 1) {
    return std::make_unique<TrackedEvaluator>(
        std::make_unique<mpi::MpiEvaluator>(MPI_COMM_WORLD, EvaluatorOptions(threads)));
  }
#endif
  return MakeEvaluator(threads);
}

const std::atomic<bool>* AgreedStop(const std::atomic<bool>* local) {
#if SGES_HAS_MPI
  if (ranks > 1 && live_evaluator) {
    live_evaluator->set_stop_requested(local);
    return live_evaluator->agreed_stop();
  }
#endif
  return local;
}

std::uint64_t FromOutputRank(std::uint64_t value) {
#if SGES_HAS_MPI
  if (ranks > 1) mpi::Check(MPI_Bcast(&value, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
#endif
  return value;
}

bool FromOutputRank(bool value) { return FromOutputRank(static_cast<std::uint64_t>(value ? 1 : 0)) != 0; }

void OnOutputRank(const std::function<void()>& write) {
  if (ranks <= 1) {
    write();
    return;
  }
#if SGES_HAS_MPI
  enum Kind : std::uint64_t { kOk = 0, kUsage = 1, kInvalid = 2, kFailure = 3 };
  std::uint64_t kind = kOk;
  std::string message;
  std::exception_ptr error;
  if (rank == 0) {
    try {
      write();
    } catch (const UsageError& e) {
      kind = kUsage;
      message = e.what();
      error = std::current_exception();
    } catch (const std::invalid_argument& e) {
      kind = kInvalid;
      message = e.what();
      error = std::current_exception();
    } catch (const std::exception& e) {
      kind = kFailure;
      message = e.what();
      error = std::current_exception();
    } catch (...) {
      kind = kFailure;
      message = "unknown exception";
      error = std::current_exception();
    }
  }
  kind = FromOutputRank(kind);
  if (kind == kOk) return;
  message.resize(FromOutputRank(static_cast<std::uint64_t>(message.size())));
  mpi::Check(MPI_Bcast(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, MPI_COMM_WORLD),
             "MPI_Bcast");
  if (error) std::rethrow_exception(error);
  if (kind == kUsage) throw UsageError(message);
  if (kind == kInvalid) throw std::invalid_argument(message);
  throw std::runtime_error(message);
#endif
}

int AgreedStopSignal() {
  int signal = StopSignal();
#if SGES_HAS_MPI
  if (ranks > 1) {
    mpi::Check(MPI_Allreduce(MPI_IN_PLACE, &signal, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  }
#endif
  return signal;
}

int RunCommand(const CommandAction& action, const FailureDescriber& describe) {
  std::exception_ptr error;
  try {
    return action();
  } catch (...) {
    error = std::current_exception();
  }
  const auto [status, message] = describe(error);
  if (ranks <= 1) {
    std::cerr << message << "\n";
    return status;
  }
#if SGES_HAS_MPI
  // Rank 0 reports at once, in case the launcher kills the job while we wait for the others.
  if (rank == 0) Say(message);
  // Did every rank fail? Then the failure was collective (an objective that threw on some rank, a bad
  // flag), and the job can end cleanly. Otherwise the other ranks are blocked waiting for this one.
  MPI_Request request;
  bool all_failed = MPI_Ibarrier(failure_comm, &request) == MPI_SUCCESS;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (int done = 0; all_failed && !done;) {
    if (MPI_Test(&request, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) all_failed = false;
    if (!done && std::chrono::steady_clock::now() > deadline) all_failed = false;
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!all_failed) {
    if (rank != 0) Say("sges: rank " + std::to_string(rank) + ": " + message.substr(6));
    Say("sges: rank " + std::to_string(rank) + ": not every rank failed with it; aborting the job");
    MPI_Abort(MPI_COMM_WORLD, status);
    return status;
  }
  // Every rank failed: rank 0 adds the messages of other ranks that differ from its own.
  int length = static_cast<int>(message.size());
  std::vector<int> lengths(static_cast<size_t>(rank == 0 ? ranks : 0));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, failure_comm);
  std::vector<int> offsets(lengths.size(), 0);
  int total = 0;
  for (size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = total;
    total += lengths[r];
  }
  std::string all(static_cast<size_t>(total), '\0');
  MPI_Gatherv(message.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
              failure_comm);
  for (int r = 1; r < static_cast<int>(lengths.size()); ++r) {
    const std::string other = all.substr(static_cast<size_t>(offsets[r]), static_cast<size_t>(lengths[r]));
    if (other != message) Say("sges: rank " + std::to_string(r) + ": " + other.substr(6));
  }
#else
  Say(message);
#endif
  return status;
}

OutputRank SessionRanks() {
  OutputRank ranks;
  ranks.is_output = [] { return IsOutputRank(); };
  ranks.on_output = [](const std::function<void()>& write) { OnOutputRank(write); };
  ranks.agree = [](bool value) { return FromOutputRank(value); };
  ranks.agree_number = [](std::uint64_t value) { return FromOutputRank(value); };
  return ranks;
}

}  // namespace sges::cli
