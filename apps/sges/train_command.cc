// `sges train` and `sges eval`: policy search (linear or MLP policies) on the MuJoCo locomotion tasks.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "commands.h"
#include "parallel.h"
#include "recorded_options.h"
#include "sges/checkpoint.h"
#include "sges/config.h"
#include "sges/core/atomic_file.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/factories.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/presets.h"
#include "sges/rl/trainer.h"
#include "sges/rl/training_setup.h"
#include "sges/session/resume_budget.h"
#include "sges/session/run_session.h"
#include "sges/strategy_registry.h"
#include "sges_git_commit.h"
#include "signals.h"
#include "strategy_flags.h"
#if SGES_HAS_MUJOCO
#include "sges/mujoco/environments.h"
#include "sges/mujoco/error.h"
#endif

namespace sges::cli {
namespace {

struct TrainFlags {
  std::string env;
  std::string algo = "sges";
  std::string preset = "paper";
  std::optional<std::uint64_t> seed;
  int threads = 1;
  std::string out;
  bool force = false;
  int save_every = 10;
  OptionFlags options;  // the strategies' and the trainer's, from their descriptions
  bool quiet = false;
  int checkpoint_every = 10;
  std::string resume;
};

std::unique_ptr<rl::Environment> MakeEnv(const std::string& name) {
#if SGES_HAS_MUJOCO
  try {
    return mujoco::MakeEnvironment(name);
  } catch (const mujoco::LoadError& e) {
    throw UsageError(e.what());  // a missing or malformed model file is bad input
  }
#else
  throw std::runtime_error("this sges was built without MuJoCo: no environment '" + name + "'");
#endif
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

constexpr const char* kProgressHeader =
    "iteration,timesteps,episodes,train_return_mean,eval_return_mean,eval_return_std,eval_return_min,"
    "eval_return_max,alpha,unstable_episodes,steps_per_second,seconds";

std::string Num(double v) { return std::isnan(v) ? "" : Str(v); }

// One line of progress.csv, without its newline.
std::string ProgressLine(const rl::TrainRecord& r) {
  return Str(r.iteration) + ',' + Str(r.timesteps) + ',' + Str(r.episodes) + ',' + Num(r.train_return_mean) +
         ',' + Num(r.eval.mean) + ',' + Num(r.eval.std) + ',' + Num(r.eval.min) + ',' + Num(r.eval.max) +
         ',' + Num(r.alpha) + ',' + Str(r.unstable_episodes) + ',' + Num(r.steps_per_second) + ',' +
         Num(r.seconds);
}

// Returns the first iterations lines of file after its header: the rows of the iterations a checkpoint
// holds (a run killed after it wrote more). Throws CheckpointError, naming checkpoint, if there are fewer.
std::vector<std::string> ProgressLines(const std::filesystem::path& file, std::int64_t iterations,
                                       const std::string& checkpoint) {
  std::string text;
  try {
    text = ReadFile(file.string());
  } catch (const std::runtime_error& e) {
    throw CheckpointError(checkpoint + ": its progress cannot be read: " + e.what());
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kProgressHeader)
    throw CheckpointError(checkpoint + ": " + file.string() + " does not start with the progress header");
  std::vector<std::string> lines;
  while (static_cast<std::int64_t>(lines.size()) < iterations && std::getline(in, line)) {
    if (line.substr(0, line.find(',')) != Str(static_cast<std::int64_t>(lines.size()) + 1)) break;
    lines.push_back(line);
  }
  if (static_cast<std::int64_t>(lines.size()) < iterations) {
    throw CheckpointError(checkpoint + ": " + file.string() + " has the rows of " +
                          Str(static_cast<std::int64_t>(lines.size())) + " iterations, the checkpoint " +
                          Str(iterations));
  }
  return lines;
}

// Returns the eval_return_mean of the last line that has one; NaN if none has.
double LastEvaluation(const std::vector<std::string>& lines) {
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    std::size_t at = 0;
    for (int field = 0; field < 4; ++field) at = it->find(',', at) + 1;
    const std::string value = it->substr(at, it->find(',', at) - at);
    if (!value.empty()) return std::stod(value);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Real(const nlohmann::json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

rl::TrainRecord RowFromJson(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 13)
    throw CheckpointError("checkpoint: a progress row must have 13 fields");
  rl::TrainRecord r;
  r.iteration = JsonInteger<std::int64_t>(j[0]);
  r.timesteps = JsonInteger<std::int64_t>(j[1]);
  r.episodes = JsonInteger<std::int64_t>(j[2]);
  r.train_return_mean = Real(j[3]);
  r.eval.mean = Real(j[4]);
  r.eval.std = Real(j[5]);
  r.eval.min = Real(j[6]);
  r.eval.max = Real(j[7]);
  r.alpha = Real(j[8]);
  r.unstable_episodes = JsonInteger<std::int64_t>(j[9]);
  r.steps_per_second = Real(j[10]);
  r.seconds = Real(j[11]);
  r.eval.episodes = JsonInteger<int>(j[12]);
  return r;
}

// The options that only say where a training stops: a resumed one may be given a larger budget, and goes on
// exactly as a run given that budget from the start would have.
const std::vector<std::string> kBudgetKeys = {"timesteps", "iterations"};
// The options that do not change the results: the thread counts and the checkpoint period.
const std::vector<std::string> kFreeKeys = {"threads", "cmaes-threads", "checkpoint-every"};

void WriteProgressRow(std::ofstream& out, const rl::TrainRecord& r) {
  out << ProgressLine(r) << '\n';
  out.flush();
}

// Throws if progress.csv could not be opened or written (a full disk, a file size limit): its rows would be
// lost silently.
void CheckProgressWritten(const std::ofstream& progress, const std::filesystem::path& dir) {
  if (!progress) {
    throw std::runtime_error("cannot write '" + (dir / "progress.csv").string() + "'");
  }
}

// The defaults --help shows for train: a value every preset shares, or "per --preset".
std::map<std::string, std::string> PresetDefaults() {
  std::map<std::string, std::string> shown;
  std::map<std::string, std::set<std::string>> values;  // as text
  for (const rl::RlPreset& p : rl::Presets()) {
    const nlohmann::json o = SgesOptions::Description().ToJson(rl::PaperSgesOptions(p, 0));
    const nlohmann::json a = SgesOptions::Description().ToJson(rl::AuthorsCodeSgesOptions(p.env, 0));
    const nlohmann::json t = rl::TrainerOptions::Description().ToJson(rl::PaperTrainerOptions(p, 0));
    for (const auto* j : {&o, &a, &t}) {
      for (const auto& [key, value] : j->items()) {
        values[key].insert(value.is_string() ? value.get<std::string>() : value.dump());
      }
    }
  }
  for (const auto& [key, set] : values) {
    shown[key] = set.size() > 1 ? "per --preset" : *set.begin();
  }
  return shown;
}

int Train(const TrainFlags& f) {
  CheckThreadsFlag(f.threads);
  if (f.save_every < 1) throw UsageError("--save-every: " + Str(f.save_every) + " must be >= 1");
  if (!rl::IsTrainingPreset(f.preset)) {
    throw UsageError("--preset: unknown value '" + f.preset + "' (expected paper, authors-code or none)");
  }
  std::unique_ptr<rl::Environment> env;
  try {
    env = MakeEnv(f.env);
  } catch (const std::invalid_argument& e) {
    if (dynamic_cast<const UsageError*>(&e) != nullptr) throw;
    throw UsageError("--env: " + std::string(e.what()));
  }
  const std::uint64_t seed = DrawSeed(f.seed, SessionRanks());
  const std::map<std::string, OptionValue> given = f.options.Given();
  const auto is_given = [&given](const char* key) { return given.count(key) > 0; };
  const rl::TrainingSetup setup = rl::MakeTrainingSetup(*env, f.algo, f.preset, seed, given);
  const rl::TrainerOptions& t = setup.trainer;
  const Eigen::VectorXd& initial = setup.initial;
  const int n = static_cast<int>(initial.size());
  const StrategySettings& settings = setup.strategy;

  const bool resume = !f.resume.empty();
  if (f.checkpoint_every < 0)
    throw UsageError("--checkpoint-every: " + Str(f.checkpoint_every) + " must be >= 0");
  const std::filesystem::path dir =
      resume ? std::filesystem::path(f.resume)
      : f.out.empty()
          ? std::filesystem::path("runs") / (env->name() + "-" + f.algo + "-" + std::to_string(seed))
          : std::filesystem::path(f.out);
  RunSession session({.command = "train",
                      .out = dir.string(),
                      .files = RunFiles::InDirectory(dir.string(), "progress.csv", {"policy.json"}),
                      .resume = resume,
                      .force = f.force,
                      .budget_keys = kBudgetKeys,
                      .free_keys = kFreeKeys,
                      .checkpoint_every = f.checkpoint_every,
                      .ranks = SessionRanks()});
  const std::string& checkpoint_path = session.options().files.checkpoint;
  session.Open();

  auto evaluator = MakeRunEvaluator(f.threads);
  auto table = MakeNoiseTable(settings, f.threads);
  nlohmann::json strategy_options;
  auto strategy = MakeStrategy(settings, initial, table, &strategy_options);
  // Said once the options are known to be valid, so that a usage error is not preceded by it.
  if (!f.seed && IsOutputRank()) std::cout << "seed: " << seed << " (drawn; pass --seed to fix it)\n";
  const std::string env_name = env->name();
  rl::Trainer trainer(std::move(env), std::move(strategy), t, evaluator.get());
  nlohmann::json options = rl::TrainerOptions::Description().ToJson(t);
  options.update(strategy_options);
  options.update({{"env", env_name},
                  {"algo", f.algo},
                  {"preset", f.preset},
                  {"seed", seed},
                  {"threads", f.threads},
                  {"save-every", f.save_every},
                  {"checkpoint-every", f.checkpoint_every}});
  RequireFiniteNumbers(options);  // after the library's checks, whose messages say more
  // Only now that every option has been accepted, so that a refused one leaves no empty directory behind.
  session.Lock();

  std::vector<std::string> kept;  // progress.csv's lines of the iterations the checkpoint holds
  if (resume) {
    session.CheckBelongs(options);
    const nlohmann::json& checkpoint = session.checkpoint();
    try {
      trainer.LoadState(checkpoint.at("trainer"));
      if (checkpoint.contains("progress")) {  // a version that kept the rows in the checkpoint
        for (const auto& r : checkpoint.at("progress")) kept.push_back(ProgressLine(RowFromJson(r)));
      } else {
        kept = ProgressLines(dir / "progress.csv", trainer.strategy().iteration(), checkpoint_path);
      }
    } catch (const nlohmann::json::exception& e) {
      throw CheckpointError(checkpoint_path + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw CheckpointError(checkpoint_path + ": " + e.what());
    }
    if (trainer.Done()) {
      // Done under the new budget: a run that had not reached its own (killed or interrupted) is refused, as
      // sges run refuses a budget below what a run has spent; a finished one is left as it is.
      const ResumeVerdict verdict =
          ResumeOfTraining({trainer.timesteps(), trainer.strategy().iteration(), trainer.StopReason()},
                           checkpoint.at("options"), t.max_timesteps, t.max_iterations, dir.string());
      std::printf("sges train: %s\n", verdict.message.c_str());
      return 0;
    }
  }
  session.Begin(seed, options, {{"commit", SGES_GIT_COMMIT}, {"parameters", n}});
  std::ofstream progress;  // stays closed on ranks other than 0: only rank 0 writes files
  // Rank 0 writes the files; every rank learns whether it could (OnOutputRank), and fails with it if not.
  OnOutputRank([&] {
    // The file grows a row per iteration. On resume the rows after the checkpoint (if the run was killed)
    // are dropped: the file restarts from it. Written at once, so that a run killed during its first
    // iteration leaves a progress.csv with its header.
    std::string text = std::string(kProgressHeader) + "\n";
    for (const std::string& line : kept) text += line + "\n";
    WriteFileAtomically((dir / "progress.csv").string(), text);
    progress.open(dir / "progress.csv", std::ios::app);
    CheckProgressWritten(progress, dir);
  });
  const nlohmann::json meta = {{"algo", f.algo}, {"seed", seed}};
  auto save_policy = [&] {
    OnOutputRank(
        [&] { WriteFileAtomically((dir / "policy.json").string(), trainer.PolicyJson(meta).dump() + "\n"); });
  };

  // The state only: progress.csv holds the rows, so a checkpoint's size does not grow with the run.
  const auto state = [&] {
    nlohmann::json saved;
    trainer.SaveState(&saved);
    return nlohmann::json{{"trainer", std::move(saved)}};
  };
  double last_eval = LastEvaluation(kept);
  const std::atomic<bool>* stop = AgreedStop(InstallStopHandlers());
  while (!trainer.Done() && !stop->load()) {
    const rl::TrainRecord row = trainer.Step();
    OnOutputRank([&] {
      WriteProgressRow(progress, row);
      CheckProgressWritten(progress, dir);
    });
    if (row.eval.episodes > 0) last_eval = row.eval.mean;
    if (row.iteration % f.save_every == 0 || trainer.Done()) save_policy();
    if (trainer.Done()) {
      session.FinalCheckpoint(state);
    } else if (session.CheckpointDue(row.iteration)) {
      session.Checkpoint(state);
    }
    if (!f.quiet) {
      double frac = 0;
      if (t.max_timesteps > 0) frac = std::max(frac, double(row.timesteps) / t.max_timesteps);
      if (t.max_iterations > 0) frac = std::max(frac, double(row.iteration) / t.max_iterations);
      const double eta = frac > 0 ? row.seconds * (1 - frac) / frac : NAN;
      std::fprintf(
          stderr,
          "iter %5lld  steps %10lld/%lld  eval %9.2f  train %9.2f  alpha %5.3f  %7.0f steps/s  ETA %s\n",
          static_cast<long long>(row.iteration), static_cast<long long>(row.timesteps),
          static_cast<long long>(t.max_timesteps), last_eval, row.train_return_mean, row.alpha,
          row.steps_per_second, Duration(eta).c_str());
    }
  }
  if (stop->load()) {
    session.FinalCheckpoint(state);
    save_policy();
    // Every rank stopped after the same iteration, but the signal may have reached only one of them.
    const int signal = AgreedStopSignal();
    std::fprintf(stderr, "sges: interrupted by signal %d; checkpoint written, continue with --resume %s\n",
                 signal, dir.string().c_str());
    return 128 + signal;
  }
  if (const std::string stopped = trainer.StopReason(); !stopped.empty()) {
    std::printf("sges train: stopped before the budget: %s\n", stopped.c_str());
  }
  // The first of the two limits to be reached ends a training: say so when the iteration cap came first, so
  // that a --timesteps that was not reached (given on --resume, say) is not a surprise.
  if (t.max_iterations > 0 && trainer.strategy().iteration() >= t.max_iterations && t.max_timesteps > 0 &&
      trainer.timesteps() < t.max_timesteps) {
    std::printf(
        "sges train: stopped at the iteration cap (--iterations %lld%s) after %lld of the %lld timesteps "
        "of --timesteps\n",
        static_cast<long long>(t.max_iterations), is_given("iterations") ? "" : ", the preset's",
        static_cast<long long>(trainer.timesteps()), static_cast<long long>(t.max_timesteps));
  }
  std::printf("sges train: env=%s algo=%s seed=%llu iterations=%lld timesteps=%lld eval_return=%.2f out=%s\n",
              env_name.c_str(), f.algo.c_str(), static_cast<unsigned long long>(seed),
              static_cast<long long>(trainer.strategy().iteration()),
              static_cast<long long>(trainer.timesteps()), last_eval, dir.string().c_str());
  return 0;
}

int Eval(const std::string& path, int episodes, std::uint64_t seed, int threads) {
  if (episodes < 1) throw UsageError("--episodes: " + Str(episodes) + " must be >= 1");
  CheckThreadsFlag(threads);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("--policy: '" + path + "' is not valid JSON (" + e.what() + ")");
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--policy: ") + e.what());
  }
  const std::string bad = "--policy: '" + path + "' is not a usable policy: ";
  rl::Policy policy;
  try {
    policy = rl::Policy::FromJson(doc);
  } catch (const std::invalid_argument& e) {
    throw UsageError(bad + e.what());
  }
  std::unique_ptr<rl::Environment> env;
  try {
    env = MakeEnv(policy.env);
  } catch (const UsageError&) {
    throw;  // the task's model file, not the policy, is bad: MakeEnv's message names it
  } catch (const std::invalid_argument& e) {
    throw UsageError(bad + e.what());  // an unknown task
  }
  if (env->observation_size() != policy.observation_size || env->action_size() != policy.action_size) {
    throw UsageError(bad + "its sizes " + Str(policy.observation_size) + " x " + Str(policy.action_size) +
                     " are not those of " + env->name() + " (" + Str(env->observation_size()) + " x " +
                     Str(env->action_size()) + ")");
  }
  auto evaluator = MakeRunEvaluator(threads);
  const rl::ReturnSummary s = rl::EvaluatePolicy(policy, std::move(env), seed, episodes, evaluator.get());
  std::printf("sges eval: env=%s episodes=%d mean=%.3f std=%.3f min=%.3f max=%.3f mean_steps=%.1f\n",
              policy.env.c_str(), s.episodes, s.mean, s.std, s.min, s.max, s.mean_steps);
  return 0;
}

}  // namespace

void AddTrainCommand(CLI::App* app, CommandAction* action) {
  auto* cmd = app->add_subcommand("train", "Train a linear or MLP policy on a MuJoCo task");
  cmd->fallthrough();
  auto f = std::make_shared<TrainFlags>();
  cmd->add_option("--env", f->env,
                  "Task: HalfCheetah-v2, Swimmer-v2, Ant-v2, Humanoid-v2, Hopper-v2, Walker2d-v2")
      ->required();  // with --resume it comes from the run's config.json
  cmd->add_option(
         "--algo", f->algo,
         "Algorithm: sges, es (Vanilla ES: SGES's estimator and step rule with alpha = 0), ars (ARS V2-t: "
         "Gaussian directions, plain SGD, a reset per rollout), ges, asebo, cmaes or sep-cmaes")
      ->capture_default_str()
      ->check(CLI::IsMember({"sges", "es", "ars", "ges", "asebo", "cmaes", "sep-cmaes"}));
  cmd->add_option("--preset", f->preset,
                  "paper (the paper's algorithm with the authors' settings), authors-code (what the authors' "
                  "code ran: --feedback-lag, --empty-group skip, --pair-resets independent; Ant-v2 with "
                  "HalfCheetah-v2's numbers, Humanoid-v2 with Gaussian directions, Swimmer-v2 with --mixing "
                  "blend) or none (our small defaults)")
      ->capture_default_str();
  cmd->add_option("--seed", f->seed, "Run seed (drawn and printed if absent)")->transform(SeedValidator());
  cmd->add_option("--threads", f->threads, "Rollout worker threads")->capture_default_str();
  cmd->add_option("--out", f->out, "Output directory (default runs/<env>-<algo>-<seed>)");
  cmd->add_flag("--force", f->force, "Overwrite a run already in --out");
  cmd->add_option("--save-every", f->save_every, "Write policy.json every N iterations")
      ->capture_default_str();
  std::vector<OptionField> fields = rl::TrainerOptions::Description().fields();
  for (const OptionField& field : AllAlgorithmFields()) fields.push_back(field);
  f->options.Add(cmd, fields, {"seed"}, PresetDefaults());
  cmd->add_flag("--quiet", f->quiet, "No progress line");
  cmd->add_option("--checkpoint-every", f->checkpoint_every,
                  "A checkpoint at most every N iterations, as fast as the disk allows; the last one always "
                  "(at the end and on SIGINT/SIGTERM; 0: only the last)")
      ->capture_default_str();
  cmd->add_option("--resume", f->resume, "Continue the run in this directory from its checkpoint")
      ->excludes("--out")
      ->excludes("--force");
  cmd->callback([action, f] { *action = [f] { return Train(*f); }; });

  auto* ev = app->add_subcommand("eval", "Replay a saved policy and print its returns");
  ev->fallthrough();
  auto path = std::make_shared<std::string>();
  auto episodes = std::make_shared<int>(10);
  auto seed = std::make_shared<std::uint64_t>(0);
  auto threads = std::make_shared<int>(1);
  ev->add_option("--policy", *path, "policy.json written by sges train")->required();
  ev->add_option("--episodes", *episodes, "Episodes")->capture_default_str();
  ev->add_option("--seed", *seed, "Seed of the reset noise")
      ->capture_default_str()
      ->transform(SeedValidator());
  ev->add_option("--threads", *threads, "Worker threads")->capture_default_str();
  ev->callback([action, path, episodes, seed, threads] {
    *action = [=] { return Eval(*path, *episodes, *seed, *threads); };
  });
}

}  // namespace sges::cli
