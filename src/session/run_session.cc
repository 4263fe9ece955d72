#include "sges/session/run_session.h"

#include <chrono>
#include <utility>

#include "sges/checkpoint.h"
#include "sges/loop/loop.h"
#include "sges/session/recorded_options.h"
#include "sges/session/session_record.h"

namespace sges {
namespace {

// Checkpoints a Loop for a session: when the session says one is due after an iteration, and at the end.
class SessionCheckpointer : public Observer {
 public:
  SessionCheckpointer(RunSession* session,
                      std::function<nlohmann::json(const RunResult&, const Strategy&)> state)
      : session_(session), state_(std::move(state)) {}
  std::optional<Stop> OnIteration(const Loop& loop) override {
    if (session_->CheckpointDue(loop.result().history.back().iteration)) {
      session_->Checkpoint([&] { return state_(loop.RefreshedResult(), loop.strategy()); });
    }
    return std::nullopt;
  }
  void OnEnd(const Loop& loop) override {
    session_->FinalCheckpoint([&] { return state_(loop.result(), loop.strategy()); });
  }

 private:
  RunSession* session_;
  std::function<nlohmann::json(const RunResult&, const Strategy&)> state_;
};

// The output of a session's files: its rows or its config say that a run is there.
OutputDirectoryOptions DirectoryOf(const SessionOptions& options) {
  return {.directory = options.files.directory,
          .out = options.out,
          .markers = {options.files.rows, options.files.config},
          .resume = options.resume,
          .force = options.force,
          .ranks = options.ranks};
}

}  // namespace

RunSession::RunSession(SessionOptions options)
    : options_(std::move(options)), directory_(DirectoryOf(options_)) {}

RunSession::~RunSession() = default;

void RunSession::Open() {
  if (!has_output()) return;
  directory_.Open();
  if (options_.resume) checkpoint_ = ReadCheckpoint(options_.files.checkpoint);
}

void RunSession::CheckBelongs(const nlohmann::json& options) const {
  const std::string& path = options_.files.checkpoint;
  if (checkpoint_.value("kind", "") != options_.command)
    throw CheckpointError(path + ": not a checkpoint of sges " + options_.command);
  std::vector<std::string> keys = options_.budget_keys;
  keys.insert(keys.end(), options_.free_keys.begin(), options_.free_keys.end());
  if (!SameRun(WithoutKeys(checkpoint_.at("options"), keys), WithoutKeys(options, keys))) {
    throw CheckpointError(path + ": the checkpoint belongs to another run (its options differ from " +
                          options_.files.config + ")");
  }
}

void RunSession::Lock() { directory_.Lock(); }

void RunSession::Begin(std::uint64_t seed, const nlohmann::json& options, const nlohmann::json& extra) {
  if (!has_output()) return;
  Lock();
  const RunFiles& files = options_.files;
  // A resume with a new budget records it, so that the next --resume without flags keeps it.
  const bool write_config =
      !options_.resume || !SameValues(checkpoint_.at("options"), options, options_.budget_keys);
  options_.ranks.on_output([&] {
    // Temporaries left by a run killed while it wrote one of its files (never read, but they would pile up):
    // those of this run's files whose process is gone, and nothing else of a directory other runs may share.
    std::vector<std::string> own = {files.rows, files.config, files.checkpoint};
    own.insert(own.end(), files.others.begin(), files.others.end());
    directory_.RemoveStaleTemporaries(own);
    if (write_config) {
      nlohmann::json fields = {{"seed", seed}};
      if (extra.is_object()) fields.update(extra);
      WriteSessionRecord(files.config, SessionRecord(options_.command, options, fields));
    }
    writer_ = std::make_unique<CheckpointWriter>(
        files.checkpoint,
        nlohmann::json{{"format", "sges-checkpoint"}, {"kind", options_.command}, {"options", options}});
  });
}

bool RunSession::CheckpointDue(std::int64_t iteration) {
  const int every = options_.checkpoint_every;
  if (!has_output() || every <= 0 || (!owed_ && iteration % every != 0)) return false;
  const OutputRank& ranks = options_.ranks;
  // The output process decides (the writer and the clock are its own), and every process follows.
  owed_ = !ranks.agree(ranks.is_output() && writer_ && !writer_->Busy() &&
                       std::chrono::steady_clock::now() >= next_state_);
  return !owed_;
}

void RunSession::Checkpoint(const std::function<nlohmann::json()>& state) {
  if (!has_output()) return;
  options_.ranks.on_output([&] {
    writer_->ThrowIfFailed();
    if (writer_->Busy()) return;
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json made = state();
    const auto end = std::chrono::steady_clock::now();
    const double share = options_.checkpoint_share;
    next_state_ = share > 0 ? end + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>((end - start) / share))
                            : end;
    writer_->Offer(std::move(made));
  });
}

void RunSession::FinalCheckpoint(const std::function<nlohmann::json()>& state) {
  if (!has_output()) return;
  options_.ranks.on_output([&] { writer_->WriteNow(state()); });
}

void RunSession::AttachTo(RunOptions* run,
                          std::function<nlohmann::json(const RunResult&, const Strategy&)> state) {
  if (!has_output()) return;
  observer_ = std::make_unique<SessionCheckpointer>(this, std::move(state));
  run->observers.push_back(observer_.get());
}

}  // namespace sges
