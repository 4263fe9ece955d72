#include "sges/experiments/compare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "sges/cmaes/cmaes_options.h"
#include "sges/config.h"
#include "sges/core/format.h"
#include "sges/core/option_error.h"
#include "sges/experiments/compare_figures.h"
#include "sges/experiments/compare_report.h"
#include "sges/experiments/compare_results.h"
#include "sges/experiments/machine_info.h"
#include "sges/experiments/plots.h"
#include "sges/experiments/progress_meter.h"
#include "sges/history_csv.h"
#include "sges/problems/functions.h"
#include "sges/session/output_directory.h"
#include "sges/session/recorded_options.h"
#include "sges/session/session_record.h"
#include "sges_git_commit.h"

namespace sges::experiments {
namespace {

namespace fs = std::filesystem;

// The files and directories a comparison writes into its output directory.
const char* const kOutputs[] = {"compare.json", "summary.csv", "lr_selection.csv",
                                "report.md",    "runs",        "figures"};

std::string SeedsText(const std::vector<std::uint64_t>& seeds) {
  std::string text;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!text.empty()) text += ',';
    text += std::to_string(seeds[i]);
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

// Builds every distinct strategy once before anything runs, so that a bad option is refused up front.
void Preflight(const CompareSettings& s, const StrategyMaker& make,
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
      make(s, spec, InitialPoint(spec.seed, s.dim), table);
    } catch (const std::invalid_argument& e) {
      // A refused option names its flag (its key) too.
      const auto* option = dynamic_cast<const OptionError*>(&e);
      const std::string flag = option != nullptr && !option->key().empty() ? "--" + option->key() + ": " : "";
      throw SettingsError(
          "--algos " + spec.algo +
          (spec.kind == RunKind::kSubspace ? " with --ks " + Str(spec.k) : " with --k " + Str(spec.k)) +
          ": " + flag + e.what());
    }
  }
}

// The paths of a comparison's own outputs in out.
std::vector<std::string> OutputPaths(const fs::path& out) {
  std::vector<std::string> paths;
  for (const char* name : kOutputs) paths.push_back((out / name).string());
  return paths;
}

// The output directory of job: any of the comparison's outputs there says it holds one.
OutputDirectoryOptions DirectoryOf(const CompareJob& job) {
  return {.directory = job.out.string(),
          .out = job.out.string(),
          .markers = OutputPaths(job.out),
          .holds = "a comparison",
          .force_hint = "pass --force to replace it",
          .resume = job.resume,
          .force = job.force};
}

std::string FullCommand(const CompareSettings& s, int threads, const std::string& out) {
  std::string cmd = "sges compare --funcs " + JoinNames(s.funcs) + " --algos " + JoinNames(s.algos) +
                    " --seeds " + SeedsText(s.seeds) + " --lrs " + JoinNumbers(s.lr_refs) + " --budget " +
                    std::to_string(s.budget) + " --dim " + std::to_string(s.dim) + " --pop " +
                    std::to_string(s.pop) + " --k " + std::to_string(s.k);
  if (s.sigma) cmd += " --sigma " + Str(*s.sigma);
  cmd += " --ks " + (s.ks.empty() ? std::string("none") : JoinNumbers(s.ks));
  cmd += " --variance-repeats " + std::to_string(s.variance_repeats) + " --variance-every " +
         std::to_string(s.variance_every);
  if (s.noise_table != NoiseTable::kLargeSize) cmd += " --noise-table " + std::to_string(s.noise_table);
  if (s.cmaes_max_condition != CmaesOptions{}.max_condition)
    cmd += " --cmaes-max-cond " + Str(s.cmaes_max_condition);
  cmd += " --threads " + std::to_string(threads) + " --out " + ShellQuote(out);
  return cmd;
}

// compare.json: the options under the names of `sges compare`'s flags, so that --config and --resume read
// them back.
nlohmann::json ConfigJson(const CompareSettings& s, int threads, const std::string& status) {
  nlohmann::json options = {{"funcs", JoinNames(s.funcs)},
                            {"algos", JoinNames(s.algos)},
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
  return SessionRecord("compare", options, {{"commit", SGES_GIT_COMMIT}, {"status", status}});
}

// Refuses to resume a comparison under other options than it was started with (the thread count aside);
// returns its compare.json.
nlohmann::json CheckResumable(const fs::path& out, const nlohmann::json& options) {
  const fs::path file = out / "compare.json";
  std::ifstream in(file);
  if (!in) throw SettingsError("--resume: '" + out.string() + "' holds no comparison (no compare.json)");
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
    throw SettingsError("--resume: " + file.string() + " is not a comparison's record (" + e.what() + ")");
  }
  std::string differ;
  for (const std::string& key : DifferingKeys(before, options, {"threads"}))
    differ += (differ.empty() ? "" : ", ") + key;
  if (!differ.empty()) {
    throw SettingsError("--resume: the comparison in '" + out.string() +
                        "' was started with other options (" + differ +
                        " differ); resume it with the options in " + file.string());
  }
  return record;
}

}  // namespace

CompareEnd RunComparison(const CompareSettings& s, const CompareJob& job) {
  const int threads = job.threads;
  const bool resume = job.resume;
  const fs::path& out = job.out;
  const std::string started = UtcTimestamp();
  const std::string load_start = LoadAverage();
  OutputDirectory directory(DirectoryOf(job));
  directory.Open();
  if (resume) {
    const nlohmann::json before = CheckResumable(out, ConfigJson(s, threads, "running").at("options"));
    if (before.at("status") == "complete") {
      std::printf("sges compare: %s is already complete (report: %s)\n", out.string().c_str(),
                  (out / "report.md").string().c_str());
      return CompareEnd::kAlreadyComplete;
    }
    const std::string commit = before.value("commit", "");
    if (commit != SGES_GIT_COMMIT) {
      std::fprintf(stderr,
                   "sges: note: the comparison in %s was started by the build of commit %s, this is %s: its "
                   "saved runs are kept as they are\n",
                   out.string().c_str(), commit.c_str(), SGES_GIT_COMMIT);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();

  std::map<std::uint64_t, std::shared_ptr<const NoiseTable>> tables;
  bool needs_tables = false;
  for (const auto& a : s.algos) needs_tables |= HasLearningRate(a);
  if (needs_tables) {
    for (auto seed : s.seeds) tables[seed] = NoiseTable::Shared(seed, s.noise_table, threads);
  }
  Preflight(s, job.make_strategy, tables);
  // The first iteration of every algorithm evaluates 2 * --pop points (CMA-ES's lambda is 2 * --pop too);
  // checked after Preflight, whose messages about --pop say more.
  if (const std::int64_t batch = 2 * std::int64_t{s.pop}; s.budget < batch) {
    throw SettingsError("--budget: " + Str(s.budget) + " is less than one iteration's " + Str(batch) +
                        " evaluations (2 x --pop): every run would end before its first iteration");
  }
  // Only now that every option is accepted, so that a refused one leaves no directory behind.
  directory.Lock();
  if (!resume) {
    for (const std::string& path : OutputPaths(out)) fs::remove_all(path);
  }
  // Temporaries left by a comparison killed while it wrote a file (never read, but they would pile up): those
  // of its own outputs whose process is gone, and nothing else.
  directory.RemoveStaleTemporaries(OutputPaths(out), {(out / "runs").string(), (out / "figures").string()});
  WriteSessionRecord((out / "compare.json").string(), ConfigJson(s, threads, "running"));
  const std::atomic<bool>* stop = job.stop_flag ? job.stop_flag() : nullptr;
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
  // A stop: no run starts any more, the running ones end at their next iteration; the finished ones are
  // saved as they end, and a resume takes them up again.
  int reused = 0, reused_now = 0;
  auto interrupted = [&] {
    if (stop == nullptr || !stop->load()) return false;
    progress.Close();
    WriteSessionRecord((out / "compare.json").string(), ConfigJson(s, threads, "interrupted"));
    return true;
  };

  Comparison comparison;
  comparison.settings = s;
  std::vector<RunOutcome> outcomes =
      RunAll(s, first, job.make_strategy, tables, out.string(), 0, &pool, &progress, run_all, &reused_now);
  reused += reused_now;
  if (interrupted()) return CompareEnd::kInterrupted;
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
  outcomes = RunAll(s, second, job.make_strategy, tables, out.string(), static_cast<int>(first.size()), &pool,
                    &progress, run_all, &reused_now);
  reused += reused_now;
  if (interrupted()) return CompareEnd::kInterrupted;
  for (std::size_t i = 0; i < second.size(); ++i)
    comparison.runs.push_back({second[i], std::move(outcomes[i])});
  progress.Close();

  const std::vector<SummaryRow> rows = Summarize(comparison);
  WriteSummaryCsv((out / "summary.csv").string(), rows);
  WriteLrSelectionCsv((out / "lr_selection.csv").string(), comparison);

  ReportContext ctx;
  ctx.full_command = FullCommand(s, threads, out.string());
  ctx.command = job.command_line.empty() ? ctx.full_command : job.command_line;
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
  bool figures_failed = false;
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
        figures_failed = true;
      }
    }
  }
  // A signal while the figures were drawn (gnuplot, in the same process group, got it too): every run is
  // saved, and a resume draws them again.
  if (interrupted()) return CompareEnd::kInterrupted;
  ctx.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.runs = first.size() + second.size();
  ctx.reused_runs = reused;
  WriteReport((out / "report.md").string(), comparison, rows, ctx);
  nlohmann::json done = ConfigJson(s, threads, figures_failed ? "figures failed" : "complete");
  done["runs"] = ctx.runs;
  done["seconds"] = ctx.wall_seconds;
  WriteSessionRecord((out / "compare.json").string(), done);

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
  return figures_failed ? CompareEnd::kFiguresFailed : CompareEnd::kComplete;
}

}  // namespace sges::experiments
