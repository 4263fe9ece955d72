#include "sges/session/run_session.h"

#include <filesystem>
#include <utility>

#include "sges/checkpoint.h"
#include "sges/config.h"
#include "sges/core/atomic_file.h"
#include "sges/loop/loop.h"
#include "sges/session/recorded_options.h"
#include "sges/session/session_error.h"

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

}  // namespace

RunSession::RunSession(SessionOptions options) : options_(std::move(options)) {}

RunSession::~RunSession() = default;

void RunSession::Open() {
  const RunFiles& files = options_.files;
  const OutputRank& ranks = options_.ranks;
  if (!has_output()) return;
  if (options_.resume) {
    bool busy = false;
    if (!files.directory.empty() && ranks.is_output() && std::filesystem::is_directory(files.directory))
      busy = lock_.emplace(files.directory).busy();
    if (ranks.agree(busy)) throw SessionError(DirectoryInUse("--resume", files.directory));
    checkpoint_ = ReadCheckpoint(files.checkpoint);
    return;
  }
  if (options_.force) return;
  const bool holds =
      ranks.is_output() && (std::filesystem::exists(files.rows) || std::filesystem::exists(files.config));
  if (ranks.agree(holds)) {
    throw SessionError("--out: '" + options_.out +
                       "' already holds a run (pass --force to overwrite it, --resume to continue it)");
  }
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

void RunSession::Lock() {
  const std::string& dir = options_.files.directory;
  bool busy = false;
  options_.ranks.on_output([&] {
    if (dir.empty()) return;
    std::filesystem::create_directories(dir);
    if (!lock_) busy = lock_.emplace(dir).busy();
  });
  if (options_.ranks.agree(busy)) throw SessionError(DirectoryInUse(Flag(), dir));
}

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
    for (const std::string& file : own) RemoveStaleTemporaries(file);
    if (write_config) {
      nlohmann::json doc = {
          {"command", options_.command}, {"version", SGES_VERSION}, {"seed", seed}, {"options", options}};
      if (extra.is_object()) doc.update(extra);
      WriteFileAtomically(files.config, doc.dump(2) + "\n");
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
  owed_ = !ranks.agree(ranks.is_output() && writer_ && !writer_->Busy());
  return !owed_;
}

void RunSession::Checkpoint(const std::function<nlohmann::json()>& state) {
  if (!has_output()) return;
  options_.ranks.on_output([&] {
    writer_->ThrowIfFailed();
    if (!writer_->Busy()) writer_->Offer(state());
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
