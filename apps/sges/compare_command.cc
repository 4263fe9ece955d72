// `sges compare`: the paper's black-box study in one command: a grid of functions x algorithms x seeds with
// the learning rate chosen per function, run on worker threads, summarised in CSV tables, figures and a
// report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "compare_figures.h"
#include "compare_plan.h"
#include "compare_report.h"
#include "compare_results.h"
#include "compare_runner.h"
#include "machine_info.h"
#include "parallel.h"
#include "plots.h"
#include "progress_meter.h"
#include "registry.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/config.h"
#include "sges/core/atomic_file.h"
#include "sges/core/format.h"
#include "sges/core/output_lock.h"
#include "sges/history_csv.h"
#include "sges/problems/functions.h"
#include "sges_git_commit.h"
#include "signals.h"
#include "strategy_flags.h"

namespace sges::cli {
namespace {

namespace fs = std::filesystem;

struct CompareFlags {
  std::string funcs = "sphere,rosenbrock,rastrigin,lunacek";
  std::string algos = "es,ges,sges,asebo,cmaes";
  std::string seeds = "2016..2020";
  std::string lrs = "0.5,0.1,0.01,0.001";
  std::string out;
  bool force = false;
  double budget = 1e5;
  int dim = 1000;
  int threads = 0;  // 0: every core
  int pop = 50;
  int k = 20;
  std::optional<double> sigma;
  std::string ks = "2,5,10,20,50";
  int variance_repeats = 10;
  int variance_every = 20;
  std::int64_t noise_table = NoiseTable::kDefaultSize;
  double cmaes_max_cond = CmaesOptions{}.max_condition;
  std::string resume;
};

// The files and directories a comparison writes into its output directory.
const char* const kOutputs[] = {"compare.json", "summary.csv", "lr_selection.csv",
                                "report.md",    "runs",        "figures"};

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& i : items) text += (text.empty() ? "" : ",") + i;
  return text;
}

std::string SeedsText(const std::vector<std::uint64_t>& seeds) {
  std::string text;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    text += (text.empty() ? "" : ",") + std::to_string(seeds[i]);
    if (j > i) text += ".." + std::to_string(seeds[j]);
    i = j + 1;
  }
  return text;
}

template <typename T>
std::string JoinNumbers(const std::vector<T>& values) {
  std::string text;
  for (const auto& v : values) {
    if (!text.empty()) text += ',';
    text += Str(v);
  }
  return text;
}

CompareSettings Validate(const CompareFlags& flags) {
  CompareSettings s;
  s.funcs = ParseNameList("--funcs", flags.funcs);
  const auto known_funcs = BenchmarkFunctionNames();
  for (const auto& f : s.funcs) {
    if (std::find(known_funcs.begin(), known_funcs.end(), f) == known_funcs.end()) {
      throw UsageError("--funcs: unknown function '" + f + "' (expected some of " + Join(known_funcs) + ")");
    }
  }
  s.algos = ParseNameList("--algos", flags.algos);
  std::vector<std::string> missing;
  for (const auto& a : s.algos) {
    bool found = false;
    for (const auto& e : Algorithms()) found |= e.name == a;
    if (!found) missing.push_back(a);
  }
  if (!missing.empty()) {
    std::string names;
    for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
    throw UsageError("--algos: not in the registry: " + names + " (registered: " + AlgorithmNames() + ")");
  }
  s.seeds = ParseSeedList("--seeds", flags.seeds);
  s.lr_refs = ParsePositiveList("--lrs", flags.lrs);
  s.budget = BudgetFlag(flags.budget);
  if (flags.dim < 1) throw UsageError("--dim: " + Str(flags.dim) + " must be >= 1");
  s.dim = flags.dim;
  CheckThreadsFlag(flags.threads, /*zero_is_every_core=*/true);
  if (flags.pop < 1) throw UsageError("--pop: " + Str(flags.pop) + " must be >= 1");
  s.pop = flags.pop;
  if (flags.k < 1) throw UsageError("--k: " + Str(flags.k) + " must be >= 1");
  s.k = flags.k;
  if (flags.sigma && !(*flags.sigma > 0.0 && std::isfinite(*flags.sigma))) {
    throw UsageError("--sigma: " + Str(*flags.sigma) + " must be a positive number");
  }
  s.sigma = flags.sigma;
  if (!flags.ks.empty() && flags.ks != "none") s.ks = ParsePositiveIntList("--ks", flags.ks);
  if (flags.variance_repeats < 0 || flags.variance_repeats == 1) {
    throw UsageError("--variance-repeats: " + Str(flags.variance_repeats) + " must be 0 (off) or >= 2");
  }
  s.variance_repeats = flags.variance_repeats;
  if (flags.variance_every < 1)
    throw UsageError("--variance-every: " + Str(flags.variance_every) + " must be >= 1");
  s.variance_every = flags.variance_every;
  s.noise_table = flags.noise_table;
  CheckMaxCondition(flags.cmaes_max_cond);
  s.cmaes_max_condition = flags.cmaes_max_cond;
  if (flags.out.empty() && flags.resume.empty()) throw UsageError("--out: an output directory is required");
  return s;
}

// Builds every distinct strategy once before anything runs, so that a bad option is a usage error up front.
void Preflight(const CompareSettings& s,
               const std::map<std::uint64_t, std::shared_ptr<const NoiseTable>>& tables) {
  std::vector<RunSpec> probes;
  for (const auto& algo : s.algos) {
    const double lr = HasLearningRate(algo) ? s.lr_refs.front() : 0.0;
    probes.push_back({RunKind::kGrid, s.funcs.front(), algo, s.seeds.front(), lr, s.k, false});
    if (algo == "sges") {
      for (int k : s.ks)
        probes.push_back({RunKind::kSubspace, "sphere", algo, s.seeds.front(), lr, k, false});
    }
  }
  for (const auto& spec : probes) {
    try {
      auto table = HasLearningRate(spec.algo) ? tables.at(spec.seed) : nullptr;
      MakeStrategy(ConfigFor(s, spec), InitialPoint(spec.seed, s.dim), table);
    } catch (const std::invalid_argument& e) {
      throw UsageError(
          "--algos " + spec.algo +
          (spec.kind == RunKind::kSubspace ? " with --ks " + Str(spec.k) : " with --k " + Str(spec.k)) +
          ": " + e.what());
    }
  }
}

void CheckOutput(const fs::path& out, bool force) {
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw UsageError("--out: '" + out.string() + "' exists and is not a directory");
  }
  bool previous = false;
  for (const char* name : kOutputs) previous |= fs::exists(out / name);
  if (previous && !force) {
    throw UsageError("--out: '" + out.string() + "' already holds a comparison (pass --force to replace it)");
  }
}

// Removes the temporaries left in out by a comparison killed while it wrote a file (they are never read, but
// would pile up): those of its own outputs whose process is gone, and nothing else.
void RemoveStaleOutputTemporaries(const fs::path& out) {
  for (const char* name : kOutputs) RemoveStaleTemporaries((out / name).string());
  RemoveStaleTemporariesUnder((out / "runs").string());
  RemoveStaleTemporariesUnder((out / "figures").string());
}

void ClearOutput(const fs::path& out) {
  for (const char* name : kOutputs) fs::remove_all(out / name);
  fs::create_directories(out);
}

std::string FullCommand(const CompareSettings& s, int threads, const std::string& out) {
  std::string cmd = "sges compare --funcs " + Join(s.funcs) + " --algos " + Join(s.algos) + " --seeds " +
                    SeedsText(s.seeds) + " --lrs " + JoinNumbers(s.lr_refs) + " --budget " +
                    std::to_string(s.budget) + " --dim " + std::to_string(s.dim) + " --pop " +
                    std::to_string(s.pop) + " --k " + std::to_string(s.k);
  if (s.sigma) cmd += " --sigma " + Str(*s.sigma);
  cmd += " --ks " + (s.ks.empty() ? std::string("none") : JoinNumbers(s.ks));
  cmd += " --variance-repeats " + std::to_string(s.variance_repeats) + " --variance-every " +
         std::to_string(s.variance_every);
  if (s.noise_table != NoiseTable::kDefaultSize) cmd += " --noise-table " + std::to_string(s.noise_table);
  if (s.cmaes_max_condition != CmaesOptions{}.max_condition)
    cmd += " --cmaes-max-cond " + Str(s.cmaes_max_condition);
  cmd += " --threads " + std::to_string(threads) + " --out " + ShellQuote(out);
  return cmd;
}

nlohmann::json ConfigJson(const CompareSettings& s, int threads, const std::string& status) {
  nlohmann::json options = {{"funcs", Join(s.funcs)},
                            {"algos", Join(s.algos)},
                            {"seeds", SeedsText(s.seeds)},
                            {"lrs", JoinNumbers(s.lr_refs)},
                            {"budget", s.budget},
                            {"dim", s.dim},
                            {"threads", threads},
                            {"pop", s.pop},
                            {"k", s.k},
                            {"ks", s.ks.empty() ? std::string("none") : JoinNumbers(s.ks)},
                            {"variance-repeats", s.variance_repeats},
                            {"variance-every", s.variance_every},
                            {"noise-table", s.noise_table},
                            {"cmaes-max-cond", s.cmaes_max_condition}};
  if (s.sigma) options["sigma"] = *s.sigma;
  return {{"command", "compare"},
          {"version", SGES_VERSION},
          {"commit", SGES_GIT_COMMIT},
          {"status", status},
          {"options", options}};
}

// Refuses to resume a comparison under other options than it was started with (the thread count aside);
// returns its compare.json.
nlohmann::json CheckResumable(const fs::path& out, const nlohmann::json& options) {
  const fs::path file = out / "compare.json";
  std::ifstream in(file);
  if (!in) throw UsageError("--resume: '" + out.string() + "' holds no comparison (no compare.json)");
  nlohmann::json record, before;
  try {
    record = nlohmann::json::parse(in);
    before = record.at("options");
    record.at("status").get<std::string>();
    // Added since comparisons were first recorded: an older compare.json lacks it, and --resume, reading that
    // file, gave the flag its default.
    if (before.is_object() && !before.contains("cmaes-max-cond"))
      before["cmaes-max-cond"] = CmaesOptions{}.max_condition;
  } catch (const std::exception& e) {
    throw UsageError("--resume: " + file.string() + " is not a comparison's record (" + e.what() + ")");
  }
  std::string differ;
  for (const auto& [key, value] : options.items()) {
    if (key == "threads") continue;
    if (!before.contains(key) || before.at(key) != value) differ += (differ.empty() ? "" : ", ") + key;
  }
  for (const auto& [key, value] : before.items()) {
    if (key != "threads" && !options.contains(key)) differ += (differ.empty() ? "" : ", ") + key;
  }
  if (!differ.empty()) {
    throw UsageError("--resume: the comparison in '" + out.string() + "' was started with other options (" +
                     differ + " differ); resume it with the options in " + file.string());
  }
  return record;
}

int Compare(const CompareFlags& flags) {
  const CompareSettings s = Validate(flags);
  const int threads = flags.threads > 0 ? flags.threads : LogicalCores();
  const bool resume = !flags.resume.empty();
  const fs::path out(resume ? flags.resume : flags.out);
  const std::string started = UtcTimestamp();
  const std::string invoked = InvokedCommandLine();
  const std::string load_start = LoadAverage();
  std::optional<OutputLock> lock;
  bool created = false;  // whether this command made the --out directory
  if (resume) {
    if (fs::is_directory(out) && lock.emplace(out).busy()) throw UsageError(DirectoryInUse("--resume", out));
    const nlohmann::json before = CheckResumable(out, ConfigJson(s, threads, "running").at("options"));
    if (before.at("status") == "complete") {
      std::printf("sges compare: %s is already complete (report: %s)\n", out.string().c_str(),
                  (out / "report.md").string().c_str());
      return 0;
    }
    const std::string commit = before.value("commit", "");
    if (commit != SGES_GIT_COMMIT) {
      std::fprintf(stderr,
                   "sges: note: the comparison in %s was started by the build of commit %s, this is %s: its "
                   "saved runs are kept as they are\n",
                   out.string().c_str(), commit.c_str(), SGES_GIT_COMMIT);
    }
  } else {
    CheckOutput(out, flags.force);
    created = !fs::exists(out);
    fs::create_directories(out);
    if (lock.emplace(out).busy()) throw UsageError(DirectoryInUse("--out", out));
  }
  const auto t0 = std::chrono::steady_clock::now();

  std::map<std::uint64_t, std::shared_ptr<const NoiseTable>> tables;
  bool needs_tables = false;
  for (const auto& a : s.algos) needs_tables |= HasLearningRate(a);
  if (needs_tables) {
    for (auto seed : s.seeds) tables[seed] = NoiseTable::Shared(seed, s.noise_table, threads);
  }
  try {
    Preflight(s, tables);
    // The first iteration of every algorithm evaluates 2 * --pop points (CMA-ES's lambda is 2 * --pop too);
    // checked after Preflight, whose messages about --pop say more.
    if (const std::int64_t batch = 2 * std::int64_t{s.pop}; s.budget < batch) {
      throw UsageError("--budget: " + Str(s.budget) + " is less than one iteration's " + Str(batch) +
                       " evaluations (2 x --pop): every run would end before its first iteration");
    }
  } catch (const UsageError&) {
    // A refused option leaves no trace: the directory made for it goes again (it is still empty).
    lock.reset();
    std::error_code ignored;
    if (created) fs::remove(out, ignored);
    throw;
  }
  if (!resume) ClearOutput(out);
  RemoveStaleOutputTemporaries(out);
  WriteFileAtomically((out / "compare.json").string(), ConfigJson(s, threads, "running").dump(2) + "\n");
  const std::atomic<bool>* stop = InstallStopHandlers();
  const RunAllOptions run_all{stop, resume};

  const std::vector<RunSpec> first = FirstPhaseRuns(s);
  const auto planned_second = SecondPhaseRuns(s, [&](const std::string&, const std::string&) { return 0.0; });
  std::vector<ProgressMeter::Key> keys;
  for (const auto& r : first) keys.push_back({r.func, r.algo});
  for (const auto& r : planned_second) keys.push_back({r.func, r.algo});
  const auto trials =
      std::count_if(first.begin(), first.end(), [](const RunSpec& r) { return r.kind == RunKind::kLrTrial; });
  std::fprintf(stderr,
               "sges compare: %zu runs (%zu learning-rate trials on seed %llu) on %d thread(s) into %s\n",
               keys.size(), static_cast<std::size_t>(trials),
               static_cast<unsigned long long>(s.seeds.front()), threads, out.string().c_str());
  ThreadPool pool(threads);
  ProgressMeter progress(keys, threads, stderr);
  // SIGINT / SIGTERM: no run starts any more, the running ones end at their next iteration; the finished
  // ones are saved as they end, and --resume takes them up again.
  int reused = 0, reused_now = 0;
  auto interrupted = [&] {
    if (!stop->load()) return false;
    progress.Close();
    nlohmann::json partial = ConfigJson(s, threads, "interrupted");
    WriteFileAtomically((out / "compare.json").string(), partial.dump(2) + "\n");
    std::fprintf(stderr,
                 "sges: interrupted by signal %d; the finished runs are saved, continue with "
                 "sges compare --resume %s\n",
                 StopSignal(), ShellQuote(out.string()).c_str());
    return true;
  };

  Comparison comparison;
  comparison.settings = s;
  std::vector<RunOutcome> outcomes =
      RunAll(s, first, tables, out.string(), 0, &pool, &progress, run_all, &reused_now);
  reused += reused_now;
  if (interrupted()) return StopExitStatus();
  for (std::size_t i = 0; i < first.size(); ++i)
    comparison.runs.push_back({first[i], std::move(outcomes[i])});
  comparison.lr_choices = ChooseLearningRates(s, comparison.runs);
  // The trial at the chosen learning rate is the grid run of the first seed.
  const std::size_t num_first = comparison.runs.size();
  for (const auto& choice : comparison.lr_choices) {
    for (std::size_t i = 0; i < num_first; ++i) {
      const RunRecord& r = comparison.runs[i];
      if (r.spec.kind == RunKind::kLrTrial && r.spec.func == choice.func && r.spec.algo == choice.algo &&
          r.spec.lr_ref == choice.chosen) {
        RunRecord grid = r;
        grid.spec.kind = RunKind::kGrid;
        fs::create_directories((out / grid.spec.CsvPath()).parent_path());
        WriteHistoryCsvFile((out / grid.spec.CsvPath()).string(), grid.outcome.history);
        comparison.runs.push_back(std::move(grid));
        break;
      }
    }
  }
  const std::vector<RunSpec> second =
      SecondPhaseRuns(s, [&](const std::string& func, const std::string& algo) {
        return comparison.Choice(func, algo)->chosen;
      });
  outcomes = RunAll(s, second, tables, out.string(), static_cast<int>(first.size()), &pool, &progress,
                    run_all, &reused_now);
  reused += reused_now;
  if (interrupted()) return StopExitStatus();
  for (std::size_t i = 0; i < second.size(); ++i)
    comparison.runs.push_back({second[i], std::move(outcomes[i])});
  progress.Close();

  const std::vector<SummaryRow> rows = Summarize(comparison);
  WriteSummaryCsv((out / "summary.csv").string(), rows);
  WriteLrSelectionCsv((out / "lr_selection.csv").string(), comparison);

  ReportContext ctx;
  ctx.command = invoked.empty() ? FullCommand(s, threads, out.string()) : invoked;
  ctx.full_command = FullCommand(s, threads, out.string());
  ctx.commit = SGES_GIT_COMMIT;
  ctx.version = SGES_VERSION;
  ctx.cpu = CpuModel();
  ctx.cores = LogicalCores();
  ctx.threads = threads;
  ctx.started = started;
  ctx.load_start = load_start;
  ctx.load_end = LoadAverage();
  const std::string fig_dir = (out / "figures").string();
  ctx.figures = WriteComparisonFigures(fig_dir, comparison);
  int status = 0;
  if (!HaveGnuplot()) {
    ctx.figures_note =
        "gnuplot is not installed (scripts/install-deps.sh installs it); the data files and .gp "
        "scripts are in figures/, run `gnuplot NAME.gp` there to draw them.";
    std::fprintf(stderr,
                 "sges compare: gnuplot not found: wrote the figure data and scripts to %s but no images\n",
                 fig_dir.c_str());
  } else {
    ctx.figures_drawn = true;
    for (const auto& fig : ctx.figures) {
      std::string error;
      if (!DrawFigure(fig_dir, fig.name, &error)) {
        ctx.figures_drawn = false;
        ctx.figures_note = error;
        std::fprintf(stderr, "sges compare: %s\n", error.c_str());
        status = 1;
      }
    }
  }
  // A signal while the figures were drawn (gnuplot, in the same process group, got it too): every run is
  // saved, and --resume draws them again.
  if (interrupted()) return StopExitStatus();
  ctx.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.runs = first.size() + second.size();
  ctx.reused_runs = reused;
  WriteReport((out / "report.md").string(), comparison, rows, ctx);
  nlohmann::json done = ConfigJson(s, threads, status == 0 ? "complete" : "figures failed");
  done["runs"] = ctx.runs;
  done["seconds"] = ctx.wall_seconds;
  WriteFileAtomically((out / "compare.json").string(), done.dump(2) + "\n");

  for (const auto& r : rows) {
    std::printf("%-10s %-9s median final loss %-12.6g [%.6g, %.6g]  median %.2fs%s\n", r.func.c_str(),
                r.algo.c_str(), r.median_loss, r.min_loss, r.max_loss, r.median_seconds,
                r.diverged ? (" (" + std::to_string(r.diverged) + " diverged)").c_str() : "");
  }
  // The runs executed, as counted when they were announced (the trials at the chosen learning rates also
  // serve as the first seed's grid runs, so comparison.runs holds more records than that).
  std::printf(
      "sges compare: %zu runs in %s%s; report: %s\n", first.size() + second.size(),
      FormatDuration(ctx.wall_seconds).c_str(),
      reused > 0 ? (" (" + std::to_string(reused) + " of them saved by an earlier invocation)").c_str() : "",
      (out / "report.md").string().c_str());
  return status;
}

}  // namespace

void AddCompareCommand(CLI::App* app, CommandAction* action) {
  auto* cmd = app->add_subcommand("compare",
                                  "Run the paper's black-box comparison: functions x algorithms x "
                                  "seeds, learning rates chosen per function, tables, figures, report");
  auto flags = std::make_shared<CompareFlags>();
  cmd->fallthrough();  // --config belongs to the top-level app
  cmd->add_option("--funcs", flags->funcs, "Functions, comma-separated")->capture_default_str();
  cmd->add_option("--algos", flags->algos, "Algorithms, comma-separated (see `sges list`)")
      ->capture_default_str();
  cmd->add_option("--seeds", flags->seeds, "Seeds: a..b ranges and/or a comma list; the first picks the lr")
      ->capture_default_str();
  cmd->add_option("--lrs", flags->lrs, "Candidate learning rates eta_ref (eta = eta_ref / n)")
      ->capture_default_str();
  cmd->add_option("--out", flags->out,
                  "Output directory (summary.csv, lr_selection.csv, report.md, runs/, "
                  "figures/)");
  auto* force = cmd->add_flag("--force", flags->force, "Replace a previous comparison in --out");
  cmd->add_option("--resume", flags->resume,
                  "Continue the comparison in this directory: its finished runs are kept, the rest run")
      ->excludes("--out")
      ->excludes(force);
  cmd->add_option("--budget", flags->budget, "Evaluations per run")->capture_default_str();
  cmd->add_option("--dim", flags->dim, "Dimension n")->capture_default_str();
  cmd->add_option("--threads", flags->threads, "Runs at once (each single-threaded; 0: every core)")
      ->capture_default_str();
  cmd->add_option("--pop", flags->pop, "P: antithetic pairs per iteration (CMA-ES: lambda = 2P)")
      ->capture_default_str();
  cmd->add_option("--k", flags->k, "Subspace dimension k of SGES, Guided ES and ASEBO (Tw = k)")
      ->capture_default_str();
  cmd->add_option("--sigma", flags->sigma, "Perturbation scale sigma (default 0.01/sqrt(n); CMA-ES sigma0)");
  cmd->add_option("--ks", flags->ks, "Fig. 2c: k values of the SGES runs on Sphere ('none': skip)")
      ->capture_default_str();
  cmd->add_option("--variance-repeats", flags->variance_repeats,
                  "Fig. 2b: estimates per variance probe (0: skip the probe runs)")
      ->capture_default_str();
  cmd->add_option("--variance-every", flags->variance_every, "Fig. 2b: iterations between variance probes")
      ->capture_default_str();
  cmd->add_option("--noise-table", flags->noise_table, "Entries of the shared noise table")
      ->capture_default_str();
  cmd->add_option("--cmaes-max-cond", flags->cmaes_max_cond,
                  "CMA-ES: stop once C's condition number exceeds this (pycma's tolconditioncov; 0: never)")
      ->capture_default_str();
  cmd->callback([action, flags] { *action = [flags] { return Compare(*flags); }; });
}

}  // namespace sges::cli
