// `sges run`: one strategy on one benchmark function, with its history as CSV.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.h"
#include "json_config.h"
#include "parallel.h"
#include "recorded_options.h"
#include "sges/checkpoint.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/cmaes/restarting_cmaes.h"
#include "sges/config.h"
#include "sges/core/atomic_file.h"
#include "sges/core/bounds_options.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/driver.h"
#include "sges/history_csv.h"
#include "sges/problems/functions.h"
#include "sges/session/resume_budget.h"
#include "sges/session/run_session.h"
#include "sges_git_commit.h"
#include "signals.h"
#include "strategy_flags.h"

namespace sges::cli {
namespace {

struct RunFlags {
  std::string algo = "sges";
  OptionFlags strategy;
  std::string func = "sphere";
  int dim = 1000;
  double budget = 1e5;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  std::string out;
  bool force = false;
  std::int64_t max_iterations = 0;
  double target = -std::numeric_limits<double>::infinity();
  std::string non_finite = "stop";
  int variance_repeats = 0;
  int variance_every = 1;
  int progress = 0;
  int checkpoint_every = 0;
  std::string resume;
};

// The options a run records: the strategy's (from its description) and the run's own.
nlohmann::json ResolvedOptions(const RunFlags& flags, nlohmann::json strategy_options) {
  nlohmann::json options = std::move(strategy_options);
  options["func"] = flags.func;
  options["dim"] = flags.dim;
  options["budget"] = flags.budget;
  options["max-iterations"] = flags.max_iterations;
  if (std::isfinite(flags.target)) options["target"] = flags.target;
  options["non-finite"] = flags.non_finite;
  options["variance-repeats"] = flags.variance_repeats;
  options["variance-every"] = flags.variance_every;
  options["checkpoint-every"] = flags.checkpoint_every;
  return options;
}

// Where a run with restarts records its runs (RestartRunsCsv): restarts.csv in a run directory,
// x.restarts.csv beside x.csv.
std::string RestartsFile(const RunFiles& files) {
  if (!files.directory.empty()) return files.directory + "/restarts.csv";
  return files.rows.substr(0, files.rows.size() - 4) + ".restarts.csv";
}

// The options that only say where a run stops: a resumed one may be given a larger budget (evaluations and
// iterations), and goes on exactly as a run given that budget from the start would have.
const std::vector<std::string> kBudgetKeys = {"budget", "max-iterations"};
// The options that do not change the run's results.
const std::vector<std::string> kFreeKeys = {"checkpoint-every", "threads"};

// Returns StartOutsideNote for the bounds the recorded options give: pycma warns when x0 is outside them (the
// strategies start from its projection onto the box).
std::string StartOutside(const nlohmann::json& options, const Eigen::VectorXd& x0) {
  BoundsOptions bounds;
  const auto& d = BoundsOptions::Description();
  for (const char* key : {"lower", "upper"}) {
    if (options.contains(key)) d.Set(&bounds, key, FromJsonValue(options.at(key), *d.Find(key)));
  }
  return StartOutsideNote(bounds, x0);
}

int Run(const RunFlags& flags) {
  BudgetFlag(flags.budget);
  if (flags.dim < 1) throw UsageError("--dim: " + Str(flags.dim) + " must be >= 1");
  CheckThreadsFlag(flags.threads);
  if (flags.checkpoint_every < 0)
    throw UsageError("--checkpoint-every: " + Str(flags.checkpoint_every) + " must be >= 0");
  NonFinitePolicy policy;
  if (flags.non_finite == "stop") {
    policy = NonFinitePolicy::kStop;
  } else if (flags.non_finite == "skip") {
    policy = NonFinitePolicy::kSkip;
  } else {
    throw UsageError("--non-finite: unknown value '" + flags.non_finite + "' (expected stop or skip)");
  }
  if (flags.max_iterations < 0)
    throw UsageError("--max-iterations: " + Str(flags.max_iterations) + " must be >= 0 (0: none)");
  // -inf is the default, no target; +inf would stop every run at once, and config.json could not record it.
  if (!(flags.target < std::numeric_limits<double>::infinity()))
    throw UsageError("--target: " + Str(flags.target) + " must be a number below inf");
  if (flags.variance_repeats < 0 || flags.variance_repeats == 1) {
    throw UsageError("--variance-repeats: " + Str(flags.variance_repeats) + " must be 0 (off) or >= 2");
  }
  if (flags.variance_every < 1)
    throw UsageError("--variance-every: " + Str(flags.variance_every) + " must be >= 1");
  if (flags.progress < 0) throw UsageError("--progress: " + Str(flags.progress) + " must be >= 0 (0: none)");
  const bool resume = !flags.resume.empty();
  const std::string out = resume ? flags.resume : flags.out;
  RunFiles files = out.empty() ? RunFiles{} : RunFiles::ForRun(out);
  const std::string restarts_file = out.empty() ? "" : RestartsFile(files);
  if (!out.empty()) files.others.push_back(restarts_file);
  RunSession session({.command = "run",
                      .out = out,
                      .files = files,
                      .resume = resume,
                      .force = flags.force,
                      .budget_keys = kBudgetKeys,
                      .free_keys = kFreeKeys,
                      .checkpoint_every = flags.checkpoint_every,
                      .ranks = SessionRanks()});
  const RunFiles& paths = session.options().files;
  session.Open();
  const std::uint64_t seed = session.Seed(flags.seed);
  auto f = MakeBenchmarkFunction(flags.func, flags.dim);
  const StrategySettings settings{flags.algo, seed, flags.dim, flags.strategy.Given()};
  auto table = MakeNoiseTable(settings, flags.threads);
  nlohmann::json strategy_options;
  auto strategy = MakeStrategy(settings, InitialPoint(seed, flags.dim), table, &strategy_options);
  const nlohmann::json options = ResolvedOptions(flags, std::move(strategy_options));
  RequireFiniteNumbers(options);  // after the library's checks, whose messages say more
  auto evaluator = MakeRunEvaluator(flags.threads);
  const auto* restarting = dynamic_cast<const RestartingCmaes*>(strategy.get());

  std::optional<RunResult> previous;
  if (resume) {
    session.CheckBelongs(options);
    const nlohmann::json& checkpoint = session.checkpoint();
    try {
      strategy->LoadState(checkpoint.at("strategy"));
      const nlohmann::json& saved = checkpoint.at("result");
      if (saved.contains("history")) {
        previous = RunResultFromJson(saved);  // a checkpoint of a version that kept the history in it
      } else {
        // The history file holds the checkpoint's rows (0 to its iteration), and rows of iterations after it
        // if the run was killed: those are run again.
        const std::int64_t rows = JsonCounter(saved.at("iterations")) + 1;
        std::vector<IterationRecord> history;
        try {
          history = ReadHistoryCsvFile(paths.rows, rows);
        } catch (const std::runtime_error& e) {
          throw CheckpointError(paths.checkpoint + ": its history cannot be read: " + e.what());
        }
        previous = RunResultFromJson(saved, std::move(history));
      }
    } catch (const nlohmann::json::exception& e) {
      throw CheckpointError(paths.checkpoint + ": " + e.what());
    }
    try {
      CheckContinuation(*previous, *strategy);
    } catch (const std::invalid_argument& e) {
      throw CheckpointError(paths.checkpoint + ": " + e.what());
    }
    const ResumeVerdict verdict =
        ResumeOfRun(*previous, checkpoint.at("result").at("termination").get<std::string>(),
                    checkpoint.at("options"), options, out);
    if (verdict.complete) {
      std::printf("sges run: %s\n", verdict.message.c_str());
      return 0;
    }
  }

  RunOptions run;
  run.max_evaluations = static_cast<std::int64_t>(flags.budget);
  run.max_iterations = flags.max_iterations;
  run.target_value = flags.target;
  run.non_finite = policy;
  run.variance_repeats = flags.variance_repeats;
  run.variance_every = flags.variance_every;
  run.checkpoint_every = flags.checkpoint_every;
  // Checked here, not first in Minimize, so that a refused option writes no file: a config.json left behind
  // would make the corrected command fail with "--out already holds a run".
  std::string why;
  if (!run.IsValid(&why)) throw std::invalid_argument("RunOptions: " + why);
  // Said once the options are known to be valid, so that a usage error is not preceded by it.
  if (!flags.seed && IsOutputRank()) std::cout << "seed: " << seed << " (drawn; pass --seed to fix it)\n";
  if (!resume && IsOutputRank()) {
    const std::string note = StartOutside(options, InitialPoint(seed, flags.dim));
    if (!note.empty()) std::fprintf(stderr, "sges: note: %s\n", note.c_str());
  }
  run.stop_requested = AgreedStop(InstallStopHandlers());
  if (flags.progress > 0) {
    run.on_iteration = [&](const IterationRecord& r, const Strategy&) {
      if (r.iteration % flags.progress == 0) {
        std::fprintf(stderr, "iter %6lld  evals %9lld  loss %-12.6g alpha %-6.3f  %.2fs\n",
                     static_cast<long long>(r.iteration), static_cast<long long>(r.evaluations), r.loss,
                     r.alpha, r.seconds);
      }
      return true;
    };
  }
  std::optional<HistoryCsvAppender> history;
  if (session.has_output()) {
    session.Begin(seed, options, {{"commit", SGES_GIT_COMMIT}});
    // history.csv grows a row per iteration (a killed run keeps every row it completed); the checkpoint holds
    // the state and the counters, whose size does not grow with the run.
    OnOutputRank(
        [&] { history.emplace(paths.rows, previous ? previous->history : std::vector<IterationRecord>{}); });
    run.on_row = [&](const IterationRecord& row) { OnOutputRank([&] { history->Append(row); }); };
    // A run without restarts leaves no restarts file, not even one of the run --force replaces.
    if (restarting == nullptr && !resume) OnOutputRank([&] { std::filesystem::remove(restarts_file); });
    session.AttachTo(&run, [&restarts_file](const RunResult& so_far, const Strategy& s) {
      nlohmann::json state;
      s.SaveState(&state);
      // The runs so far, as of this checkpoint (the checkpoint's strategy state holds them too).
      if (const auto* r = dynamic_cast<const RestartingCmaes*>(&s)) {
        WriteFileAtomically(restarts_file, RestartRunsCsv(r->runs()));
      }
      return nlohmann::json{{"strategy", std::move(state)}, {"result", ToJsonWithoutHistory(so_far)}};
    });
  }
  const RunResult result = Minimize(*strategy, *f, *evaluator, run, previous ? &*previous : nullptr);

  std::printf(
      "sges run: algo=%s func=%s dim=%d seed=%llu iterations=%lld evaluations=%lld final_loss=%.6g "
      "best=%.6g seconds=%.3f termination=%s\n",
      flags.algo.c_str(), flags.func.c_str(), flags.dim, static_cast<unsigned long long>(seed),
      static_cast<long long>(result.iterations), static_cast<long long>(result.evaluations),
      result.final_loss, result.best_value, result.seconds, ToString(result.termination).c_str());
  if (restarting != nullptr) {
    std::string populations;
    for (const RestartRun& r : restarting->runs())
      populations += (populations.empty() ? "" : ",") + Str(r.population);
    std::printf("sges run: %s: %zu runs, populations %s\n", restarting->name().c_str(),
                restarting->runs().size(), populations.c_str());
  }
  // Every rank stopped after the same iteration, but the signal may have reached only one of them.
  const int signal = result.termination == Termination::kUserStopped ? AgreedStopSignal() : 0;
  if (signal != 0) {
    std::fprintf(stderr, "sges: interrupted by signal %d%s\n", signal,
                 out.empty() ? "" : ("; checkpoint written, continue with --resume " + out).c_str());
    return 128 + signal;
  }
  if (result.termination == Termination::kStrategyStopped)
    std::printf("sges run: the strategy stopped: %s\n", result.message.c_str());
  if (result.termination == Termination::kBudgetExhausted && result.iterations == 0 && IsOutputRank()) {
    std::fprintf(stderr, "sges: note: --budget %s is less than one iteration's evaluations: nothing ran\n",
                 Str(flags.budget).c_str());
  }
  if (IsFailure(result.termination)) {
    std::fprintf(stderr, "sges: run failed: %s\n", result.message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

namespace {
// The defaults of `sges run` that follow from the dimension (registry.h), as --help shows them.
const std::map<std::string, std::string> kDerivedDefaults = {
    {"sigma", "0.01/sqrt(n)"}, {"lr", "0.5/n"}, {"warmup", "k"}, {"lambda", "2 * --pop"}};
}  // namespace

void AddRunCommand(CLI::App* app, CommandAction* action) {
  auto* cmd = app->add_subcommand("run", "Minimise a benchmark function with one strategy");
  auto flags = std::make_shared<RunFlags>();
  cmd->fallthrough();  // --config belongs to the top-level app
  AddAlgoFlag(cmd, &flags->algo);
  flags->strategy.Add(cmd, AllAlgorithmFields(), {"seed"}, kDerivedDefaults);
  cmd->add_option("--func", flags->func, "Function: sphere, rosenbrock, rastrigin or lunacek")
      ->capture_default_str()
      ->check(CLI::IsMember(BenchmarkFunctionNames()));
  cmd->add_option("--dim", flags->dim, "Dimension n")->capture_default_str();
  cmd->add_option("--budget", flags->budget, "Evaluation budget")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "Run seed (drawn and printed if absent)")
      ->transform(SeedValidator());
  cmd->add_option(
         "--threads", flags->threads,
         "Worker threads (batches too cheap to pay for them run on one; results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--out", flags->out,
                  "FILE.csv (config and checkpoint beside it) or a directory (history.csv, config.json, "
                  "checkpoint.ckpt)");
  cmd->add_flag("--force", flags->force, "Overwrite a run already in --out");
  cmd->add_option("--checkpoint-every", flags->checkpoint_every,
                  "A checkpoint at most every N iterations, as fast as the disk allows; the last one always "
                  "(at the end, on SIGINT/SIGTERM and on failure; 0: only the last)")
      ->capture_default_str();
  cmd->add_option("--resume", flags->resume,
                  "Continue the run in this --out path from its checkpoint (a larger --budget or "
                  "--max-iterations extends it)")
      ->excludes("--out")
      ->excludes("--force");
  cmd->add_option("--max-iterations", flags->max_iterations, "Iteration limit (0: none)")
      ->capture_default_str();
  cmd->add_option("--target", flags->target, "Stop once the loss is at or below this");
  cmd->add_option("--non-finite", flags->non_finite, "On NaN/inf values: stop or skip (the pair)")
      ->capture_default_str();
  cmd->add_option("--variance-repeats", flags->variance_repeats,
                  "R >= 2: measure the estimator variance from R repeated estimates")
      ->capture_default_str();
  cmd->add_option("--variance-every", flags->variance_every, "Measure the variance every N iterations")
      ->capture_default_str();
  cmd->add_option("--progress", flags->progress, "Print a progress line every N iterations (0: none)")
      ->capture_default_str();
  cmd->callback([action, flags] { *action = [flags] { return Run(*flags); }; });
}

}  // namespace sges::cli
