// `sges compare`: the flags of the black-box study, checked and handed to the experiments library
// (sges::experiments::RunComparison), with this command line's algorithm registry building the strategies.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "commands.h"
#include "parallel.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/core/format.h"
#include "sges/experiments/compare.h"
#include "sges/experiments/machine_info.h"
#include "sges/problems/functions.h"
#include "sges/strategy_registry.h"
#include "signals.h"
#include "strategy_flags.h"

namespace sges::cli {
namespace {

using experiments::CompareSettings;
using experiments::ParseNameList;
using experiments::ParsePositiveIntList;
using experiments::ParsePositiveList;
using experiments::ParseSeedList;
using experiments::RunSpec;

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
  std::int64_t noise_table = NoiseTable::kLargeSize;
  double cmaes_max_cond = CmaesOptions{}.max_condition;
  std::string resume;
};

// The comparison's names of CMA-ES with restarts: --algos ipop-cmaes is `sges run --algo cmaes --restarts
// ipop`.
const std::map<std::string, std::string> kRestartingCmaes = {{"ipop-cmaes", "ipop"},
                                                             {"bipop-cmaes", "bipop"}};

CompareSettings Validate(const CompareFlags& flags) {
  CompareSettings s;
  s.funcs = ParseNameList("--funcs", flags.funcs);
  const auto known_funcs = BenchmarkFunctionNames();
  for (const auto& f : s.funcs) {
    if (std::find(known_funcs.begin(), known_funcs.end(), f) == known_funcs.end()) {
      throw UsageError("--funcs: unknown function '" + f + "' (expected some of " +
                       experiments::JoinNames(known_funcs) + ")");
    }
  }
  s.algos = ParseNameList("--algos", flags.algos);
  std::vector<std::string> missing;
  for (const auto& a : s.algos) {
    bool found = kRestartingCmaes.count(a) > 0;
    for (const auto& e : Algorithms()) found |= e.name == a;
    if (!found) missing.push_back(a);
  }
  if (!missing.empty()) {
    std::string names;
    for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
    throw UsageError("--algos: not in the registry: " + names + " (registered: " + AlgorithmNames() +
                     "; and ipop-cmaes, bipop-cmaes)");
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
  CmaesOptions::Description().Find("cmaes-max-cond")->Checked(flags.cmaes_max_cond);
  s.cmaes_max_condition = flags.cmaes_max_cond;
  if (flags.out.empty() && flags.resume.empty()) throw UsageError("--out: an output directory is required");
  return s;
}

// The resolved strategy configuration of one run of a comparison: the flags of `sges run` with the
// comparison's settings, eta = eta_ref / n.
StrategySettings SettingsFor(const CompareSettings& settings, const RunSpec& spec) {
  StrategySettings s{spec.algo, spec.seed, settings.dim, {}};
  if (const auto restarts = kRestartingCmaes.find(spec.algo); restarts != kRestartingCmaes.end()) {
    s.algo = "cmaes";
    s.values["restarts"] = restarts->second;
  }
  s.values["pop"] = std::int64_t{settings.pop};
  if (settings.sigma) s.values["sigma"] = *settings.sigma;
  s.values["k"] = std::int64_t{spec.k};
  s.values["noise-table"] = settings.noise_table;
  s.values["cmaes-max-cond"] = settings.cmaes_max_condition;
  if (experiments::HasLearningRate(spec.algo)) s.values["lr"] = spec.lr_ref / settings.dim;
  return s;
}

int Compare(const CompareFlags& flags) {
  const CompareSettings s = Validate(flags);
  experiments::CompareJob job;
  job.threads = flags.threads > 0 ? flags.threads : experiments::LogicalCores();
  job.resume = !flags.resume.empty();
  job.out = job.resume ? flags.resume : flags.out;
  job.force = flags.force;
  job.command_line = experiments::InvokedCommandLine();
  job.make_strategy = [](const CompareSettings& settings, const RunSpec& spec, Eigen::VectorXd x0,
                         std::shared_ptr<const NoiseTable> table) {
    return MakeStrategy(SettingsFor(settings, spec), std::move(x0), std::move(table));
  };
  // SIGINT / SIGTERM: no run starts any more, the running ones end at their next iteration; the finished
  // ones are saved as they end, and --resume takes them up again.
  job.stop_flag = [] { return InstallStopHandlers(); };
  switch (experiments::RunComparison(s, job)) {
    case experiments::CompareEnd::kInterrupted:
      std::fprintf(stderr,
                   "sges: interrupted by signal %d; the finished runs are saved, continue with "
                   "sges compare --resume %s\n",
                   StopSignal(), experiments::ShellQuote(job.out.string()).c_str());
      return StopExitStatus();
    case experiments::CompareEnd::kFiguresFailed:
      return 1;
    case experiments::CompareEnd::kComplete:
    case experiments::CompareEnd::kAlreadyComplete:
      break;
  }
  return 0;
}

}  // namespace

void AddCompareCommand(CLI::App* app, CommandAction* action) {
  auto* cmd = app->add_subcommand("compare",
                                  "Run the paper's black-box comparison: functions x algorithms x "
                                  "seeds, learning rates chosen per function, tables, figures, report");
  auto flags = std::make_shared<CompareFlags>();
  cmd->fallthrough();  // --config belongs to the top-level app
  cmd->add_option("--funcs", flags->funcs, "Functions, comma-separated")->capture_default_str();
  cmd->add_option("--algos", flags->algos,
                  "Algorithms, comma-separated (see `sges list`; and ipop-cmaes, bipop-cmaes)")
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
  cmd->add_option("--noise-table", flags->noise_table,
                  "Entries of the shared noise table (the study reads 2^24)")
      ->capture_default_str();
  cmd->add_option("--cmaes-max-cond", flags->cmaes_max_cond,
                  "CMA-ES: stop once C's condition number exceeds this (pycma's tolconditioncov; 0: never)")
      ->capture_default_str();
  cmd->callback([action, flags] {
    *action = [flags] {
      try {
        return Compare(*flags);
      } catch (const experiments::SettingsError& e) {
        throw UsageError(e.what());  // exit status 2, and the config file that gave the value is named
      }
    };
  });
}

}  // namespace sges::cli
