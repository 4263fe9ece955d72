// RunSession: what a command that runs into an output does around its loop: the output directory and its
// lock, the seed, config.json, the checks of a resume, the removal of stale temporaries, and checkpoints
// written in the background as fast as the disk allows, the last one always.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sges/driver.h"
#include "sges/session/checkpoint_writer.h"
#include "sges/session/output_directory.h"
#include "sges/session/output_rank.h"
#include "sges/session/run_files.h"
#include "sges/session/seed.h"

namespace sges {

/// What a RunSession writes, and how.
struct SessionOptions {
  std::string command;  ///< "run" or "train": config.json's "command" and the checkpoint's "kind".
  std::string out;      ///< The output path as the user gave it, for messages.
  RunFiles files;       ///< The run's files; its directory, if any, is locked while the session lives.
  bool resume = false;  ///< Continue the run in files from its checkpoint.
  bool force = false;   ///< Overwrite a run already in files.
  /// The options that only say where a run stops: a resume may change them, and config.json then records
  /// the new values.
  std::vector<std::string> budget_keys;
  /// The options that do not change the run's results (thread counts, the checkpoint period).
  std::vector<std::string> free_keys;
  int checkpoint_every = 0;  ///< A checkpoint at most every this many iterations (0: only the last).
  OutputRank ranks;          ///< Which process writes (the default: this one).
  /// The most of the run's wall time that making checkpoint states may take on its thread: after a state that
  /// took s seconds to make, the next is made no sooner than s / checkpoint_share later (0: whenever the
  /// writer is free). It bounds what checkpoints cost a run of short iterations; the last one is always made.
  double checkpoint_share = 0.02;
};

/// One run's output, from the checks before anything is built to the last checkpoint. The output process
/// alone writes (SessionOptions::ranks); every process reads the checkpoint, and every call that says so is
/// collective. Refusals are SessionError (a flag's problem) or CheckpointError (a checkpoint's).
class RunSession {
 public:
  /// Takes the options; does nothing yet.
  explicit RunSession(SessionOptions options);
  /// Writes nothing more: waits for a background checkpoint (an error is dropped).
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// Returns DrawSeed(given) with the session's ranks (collective).
  std::uint64_t Seed(std::optional<std::uint64_t> given) const { return DrawSeed(given, options_.ranks); }
  /// Before anything is built: OutputDirectory::Open (the run's rows or config say a run is there), then, on
  /// resume, reads the checkpoint (collective).
  void Open();
  /// Returns the checkpoint read by Open (on resume; null otherwise).
  const nlohmann::json& checkpoint() const { return checkpoint_; }
  /// On resume: throws CheckpointError unless the checkpoint is of this command and records the run options
  /// describe (SameRun, the budget and free keys aside).
  void CheckBelongs(const nlohmann::json& options) const;
  /// OutputDirectory::Lock: makes the directory (once every option is accepted, so that a refused one leaves
  /// none) and takes its lock, refusing one another process holds (collective).
  void Lock();
  /// Lock(), then removes the stale temporaries of the run's files and writes config.json ({command,
  /// version, seed, options} and the fields of extra), unless a resume keeps its budget (collective).
  void Begin(std::uint64_t seed, const nlohmann::json& options, const nlohmann::json& extra = {});

  /// Returns true if a checkpoint due at iteration is to be taken now: one is due every checkpoint_every
  /// iterations, and waits (is owed) while the background writer is busy (collective when one is due).
  bool CheckpointDue(std::int64_t iteration);
  /// Hands the state state() makes to the background writer; throws the error of an earlier background
  /// write (collective; state is called on the output process only, when the writer is free).
  void Checkpoint(const std::function<nlohmann::json()>& state);
  /// Writes the last checkpoint on this thread, once the background one has landed; throws the error of
  /// either (collective).
  void FinalCheckpoint(const std::function<nlohmann::json()>& state);
  /// Adds to run's observers one that checkpoints as CheckpointDue says and writes the last checkpoint when
  /// the run ends (as RunOptions' Checkpointer would: not after an iteration that a rule stopped, which the
  /// last one covers); state(result, strategy) makes what a checkpoint holds besides format, kind and
  /// options. The observer lives as long as the session.
  void AttachTo(RunOptions* run, std::function<nlohmann::json(const RunResult&, const Strategy&)> state);

  /// Returns the options.
  const SessionOptions& options() const { return options_; }
  /// Returns true if the run has files (a run without them writes nothing, and every step is a no-op).
  bool has_output() const { return !options_.files.checkpoint.empty(); }
  /// Returns the number of checkpoints written so far (output process).
  std::int64_t checkpoints_written() const { return writer_ ? writer_->written() : 0; }

 private:
  SessionOptions options_;
  OutputDirectory directory_;  // the checks and the lock of files.directory
  nlohmann::json checkpoint_;
  std::unique_ptr<CheckpointWriter> writer_;            // made by Begin on the output process
  bool owed_ = false;                                   // a checkpoint was due while the writer was busy
  std::chrono::steady_clock::time_point next_state_{};  // no state is made before it (checkpoint_share)
  std::unique_ptr<Observer> observer_;                  // made by AttachTo
};

}  // namespace sges
