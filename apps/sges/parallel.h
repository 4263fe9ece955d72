// Running a command on several MPI ranks: who prints, which evaluator, agreed values and failures.
//
// Every rank runs the whole command with the same flags; the strategies are replicas that stay
// bit-identical because every rank receives every value (sges::mpi::MpiEvaluator). Without a launcher
// (or without MPI in the build) all of this reduces to the plain single-process behaviour.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "commands.h"
#include "sges/eval/evaluator.h"
#include "sges/session/output_rank.h"

namespace sges::cli {

/// Starts MPI if a launcher (mpirun, srun) started this process, and finalises it when destroyed.
///
/// On ranks other than 0, standard output and error are redirected to /dev/null (only rank 0 prints);
/// failures are still reported on the original standard error by RunCommand.
class ParallelScope {
 public:
  /// Initialises MPI when launched by an MPI launcher; exits with status 1 if that fails.
  ParallelScope(int* argc, char*** argv);
  /// Finalises MPI if this scope started it.
  ~ParallelScope();
  ParallelScope(const ParallelScope&) = delete;
  ParallelScope& operator=(const ParallelScope&) = delete;
};

/// Returns the number of processes running the command (1 without MPI).
int NumRanks();
/// Returns true in the process that prints and writes files: rank 0, or the only process.
bool IsOutputRank();
/// Throws UsageError naming --threads and its value unless 1 <= threads <= kMaxThreads (or, with
/// zero_is_every_core, threads is 0).
void CheckThreadsFlag(int threads, bool zero_is_every_core = false);
/// Returns an MpiEvaluator over all ranks with threads threads each if there are several ranks, else
/// MakeEvaluator(threads); callers check the flag first (CheckThreadsFlag). SGES_MPI_FAULT=RANK:ITERATION
/// makes that rank's evaluations throw (tests).
std::unique_ptr<Evaluator> MakeRunEvaluator(int threads);
/// Returns the stop flag a run should poll: local itself in one process; with several ranks, a flag that
/// every rank sees set after the same batch once any rank's local flag is set.
const std::atomic<bool>* AgreedStop(const std::atomic<bool>* local);
/// Returns rank 0's value on every rank (collective with several ranks).
std::uint64_t FromOutputRank(std::uint64_t value);
/// Returns rank 0's value on every rank (collective with several ranks).
bool FromOutputRank(bool value);
/// Runs write on the output rank only; with several ranks every rank then throws what it threw (as a
/// UsageError, std::invalid_argument or std::runtime_error with the same message), so that a file rank 0
/// cannot write ends the command on every rank instead of leaving the others waiting (collective).
void OnOutputRank(const std::function<void()>& write);
/// Returns the signal that stopped the run on some rank (the highest of every rank's StopSignal(), 0 if
/// none; collective with several ranks): a stop agreed after a signal to one rank reports it everywhere.
int AgreedStopSignal();
/// Returns the hooks through which a RunSession writes on the output rank only: IsOutputRank, OnOutputRank
/// and FromOutputRank.
OutputRank SessionRanks();
/// Gives a failure of a command its exit status and the line to print for it ("sges: ...").
using FailureDescriber = std::function<std::pair<int, std::string>(std::exception_ptr)>;
/// Runs action and returns its exit status; an exception is printed as describe says and gives its status.
/// With several ranks: if every rank failed, rank 0 prints its message (and any other rank's that differs)
/// and all return the status; if only some failed, each prints its message with its rank and the job is
/// aborted.
int RunCommand(const CommandAction& action, const FailureDescriber& describe);

}  // namespace sges::cli
