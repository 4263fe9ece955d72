// Evaluation of a candidate batch across MPI ranks, each rank running the same strategy replica.
#pragma once

#include <mpi.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sges/eval/evaluator.h"
#include "sges/eval/thread_pool.h"

namespace sges::mpi {

/// Options of an MpiEvaluator; every rank must pass the same.
struct MpiEvaluatorOptions {
  int threads = 1;                   ///< Evaluation threads per rank (>= 1).
  bool check_replicas = true;        ///< Compare every rank's batch with rank 0's (a 64-bit fingerprint).
  double stop_grace_seconds = 0.5;   ///< After a stop request, how long to wait for a silent rank ...
                                     ///< ... plus twice the longest candidate seen (it may be busy).
  int fault_rank = -1;               ///< Testing aid: this rank's evaluations throw (-1: never) ...
  std::int64_t fault_iteration = 0;  ///< ... in batches of this iteration.

  /// Returns true if usable; otherwise writes the offending field and value to why.
  bool IsValid(std::string* why) const;
};

/// Evaluates a batch on every rank of a communicator at once; all ranks receive every value.
///
/// Every rank runs the same deterministic strategy and calls Evaluate with the same batch, so no point or
/// direction is ever sent: a rank forms any candidate itself from the batch (center + coefficient x
/// direction). Candidates are self-scheduled: worker w of rank r first takes candidate r * threads + w,
/// then asks rank 0 for more each time it finishes, sending the finished values (and the objective's
/// side data, Objective::side_size() doubles each) with the request. A helper thread on rank 0 answers
/// while rank 0's own workers evaluate. A candidate that took 0.5 ms or more is handed out alone, so the
/// ranks finish within one candidate of each other however uneven the candidates are; cheaper ones go in
/// chunks of about 0.5 ms (at most remaining / (2 x workers)), so that round trips do not dominate. When
/// the batch is done, rank 0 broadcasts all values and side data; every rank copies the values and calls
/// Objective::UnpackSide for every candidate, so every replica sees bit-identical values and statistics
/// whatever the rank count.
///
/// Per batch of m candidates with s doubles of side data, each result travels twice: once to rank 0
/// (2 + s doubles, plus a 7-double header per message) and once in the broadcast, which carries
/// m (2 + s) + 3 doubles to every rank.
///
/// If the objective throws on some rank, the batch still completes; then every rank throws the same
/// CandidateError for the lowest failing candidate, naming the rank and iteration. If check_replicas
/// finds a rank whose batch differs from rank 0's, every rank throws std::runtime_error naming it. MPI
/// failures throw sges::mpi::Error. Evaluate is collective: all ranks must call it, in the same order.
///
/// Stopping: each rank's stop request (set_stop_requested, e.g. a signal handler's flag) travels with
/// the batch, and agreed_stop() becomes true on every rank after the same Evaluate call, so replicas that
/// stop at an iteration boundary all stop at the same one. Once a rank's own stop request is set, a wait
/// for a rank that stays silent longer than stop_grace_seconds plus twice the longest candidate seen so
/// far on any rank (rank 0 learns them from the results and broadcasts the longest with every batch), i.e.
/// longer than a rank still evaluating would be (it died, and the launcher is tearing the job down), throws
/// std::runtime_error naming the iteration and the ranks waited for.
class MpiEvaluator final : public Evaluator {
 public:
  /// Duplicates comm (collective over comm) and starts options.threads workers on this rank.
  MpiEvaluator(MPI_Comm comm, const MpiEvaluatorOptions& options);
  /// Frees the duplicated communicator.
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  void Evaluate(const Objective& f, const CandidateBatch& batch, std::span<double> values) override;
  /// Returns ranks x threads.
  int concurrency() const override { return size_ * threads_; }
  void ResetClones() override;
  /// Returns this process's rank.
  int rank() const { return rank_; }
  /// Returns the number of ranks.
  int size() const { return size_; }
  /// Returns how many candidates this rank has evaluated so far (all batches).
  std::int64_t local_evaluations() const { return local_evaluations_; }
  /// Sets this rank's stop request flag (may be null); it is read during every Evaluate.
  void set_stop_requested(const std::atomic<bool>* flag) { stop_requested_ = flag; }
  /// Returns a flag that is true on every rank once any rank's stop request was seen by an Evaluate.
  const std::atomic<bool>* agreed_stop() const { return &agreed_stop_; }

 private:
  struct Shared;  // The state of one Evaluate call, shared by the workers and the dispatcher.

  void PrepareClones(const Objective& f);
  void EvaluateInto(Shared& s, int worker, int j, double* slot);
  void LocalWorker(Shared& s, int worker, int loop);
  void RemoteWorker(Shared& s, int worker, int loop);
  void Dispatch(Shared& s);
  int MaxChunk(const Shared& s) const;
  void Wait(const Shared& s, MPI_Request* request, MPI_Status* status, const std::string& whom) const;
  bool StopRequested() const { return stop_requested_ && stop_requested_->load(); }
  void NoteCandidateSeconds(double seconds);
  void Finish(Shared& s, std::span<double> values);

  MPI_Comm comm_ = MPI_COMM_NULL;
  MpiEvaluatorOptions options_;
  int rank_ = 0;
  int size_ = 1;
  int threads_ = 1;
  ThreadPool pool_;
  std::vector<Eigen::VectorXd> points_;
  std::vector<std::vector<double>> messages_;
  const Objective* cloned_from_ = nullptr;
  std::vector<std::unique_ptr<Objective>> clones_;
  std::vector<double> table_;
  std::int64_t local_evaluations_ = 0;
  const std::atomic<bool>* stop_requested_ = nullptr;
  std::atomic<bool> agreed_stop_{false};
  std::atomic<double> longest_candidate_seconds_{0.0};  // the slowest candidate seen, for the stop grace
};

}  // namespace sges::mpi
