#include "sges/experiments/compare_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sges/core/atomic_file.h"
#include "sges/core/format.h"
#include "sges/experiments/progress_meter.h"

namespace sges::experiments {
namespace {

std::string Csv(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Str(v);
}

std::string Short(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "diverged" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

std::string Seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), v < 0.1 ? "%.3g" : v < 10 ? "%.2f" : "%.1f", v);
  return buf;
}

const SummaryRow* Find(const std::vector<SummaryRow>& rows, const std::string& func,
                       const std::string& algo) {
  for (const auto& r : rows) {
    if (r.func == func && r.algo == algo) return &r;
  }
  return nullptr;
}

std::string SeedText(const std::vector<std::uint64_t>& seeds) {
  std::string text;
  for (auto s : seeds) text += (text.empty() ? "" : ", ") + std::to_string(s);
  return text;
}

void TableHeader(std::ostream& md, const std::string& first, const std::vector<std::string>& algos) {
  md << "| " << first << " |";
  for (const auto& a : algos) md << " " << AlgoTitle(a) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < algos.size(); ++i) md << "---|";
  md << "\n";
}

}  // namespace

const char* SummaryCsvHeader() {
  return "func,algo,lr_ref,lr,seeds,diverged,median_final_loss,min_final_loss,max_final_loss,median_seconds,"
         "mean_seconds,median_cpu_seconds,mean_cpu_seconds";
}

void WriteSummaryCsv(const std::string& path, const std::vector<SummaryRow>& rows) {
  std::ostringstream out;
  out << SummaryCsvHeader() << "\n";
  for (const auto& r : rows) {
    out << r.func << "," << r.algo << "," << (r.lr_ref ? Csv(*r.lr_ref) : "") << ","
        << (r.lr ? Csv(*r.lr) : "") << "," << r.runs << "," << r.diverged << "," << Csv(r.median_loss) << ","
        << Csv(r.min_loss) << "," << Csv(r.max_loss) << "," << Csv(r.median_seconds) << ","
        << Csv(r.mean_seconds) << "," << Csv(r.median_cpu_seconds) << "," << Csv(r.mean_cpu_seconds) << "\n";
  }
  WriteFileAtomically(path, out.str());
}

const char* LrSelectionCsvHeader() { return "func,algo,seed,lr_ref,lr,final_loss,termination,chosen"; }

void WriteLrSelectionCsv(const std::string& path, const Comparison& c) {
  std::ostringstream out;
  out << LrSelectionCsvHeader() << "\n";
  for (const auto& choice : c.lr_choices) {
    for (const auto& cand : choice.candidates) {
      out << choice.func << "," << choice.algo << "," << choice.seed << "," << Csv(cand.lr_ref) << ","
          << Csv(cand.lr_ref / c.settings.dim) << "," << Csv(cand.final_loss) << ","
          << ToString(cand.termination) << "," << (cand.lr_ref == choice.chosen ? 1 : 0) << "\n";
    }
  }
  WriteFileAtomically(path, out.str());
}

void WriteReport(const std::string& path, const Comparison& c, const std::vector<SummaryRow>& rows,
                 const ReportContext& ctx) {
  const CompareSettings& s = c.settings;
  std::ostringstream md;
  md << "# Black-box comparison: " << s.funcs.size() << " functions, " << s.algos.size() << " algorithms, "
     << s.seeds.size() << " seeds\n\n";
  md << "Written by `sges compare` (sges " << ctx.version << ", commit `" << ctx.commit << "`) on "
     << ctx.started << ".\n\n";
  md << "- Command: `" << ctx.command << "`\n";
  md << "- Every setting spelled out: `" << ctx.full_command << "`\n";
  md << "- Machine: " << ctx.cpu << ", " << ctx.cores << " logical cores; " << ctx.threads
     << " run(s) at a time, each run single-threaded (serial evaluator). Load average (1, 5, 15 min) at the "
        "start: "
     << ctx.load_start << ", at the end: " << ctx.load_end
     << " (a load above the core count means other processes shared the cores and slowed the runs).\n";
  md << "- Total wall time: " << FormatDuration(ctx.wall_seconds) << " for " << ctx.runs
     << " runs (learning-rate trials, grid, variance-probe and k runs; the trials at the chosen learning "
        "rates "
        "are also the first seed's grid runs)";
  if (ctx.reused_runs > 0) {
    md << ". This invocation resumed an interrupted comparison: " << ctx.reused_runs
       << " of the runs had been saved by an earlier one; the total is this invocation's, each run's own "
          "time "
          "is in the tables";
  }
  md << ".\n";
  md << "- Setting: n = " << s.dim << ", budget " << s.budget << " evaluations per run, P = " << s.pop
     << " antithetic pairs (" << 2 * s.pop << " evaluations per iteration; CMA-ES lambda = " << 2 * s.pop
     << "), k = " << s.k << ", Tw = k, sigma = "
     << (s.sigma ? Str(*s.sigma) : "0.01/sqrt(n) = " + Short(0.01 / std::sqrt(static_cast<double>(s.dim))))
     << " (CMA-ES: sigma0 = sigma), theta0 ~ N(0, I) from the seed; seeds " << SeedText(s.seeds);
  if (std::any_of(s.algos.begin(), s.algos.end(), [](const std::string& a) { return !HasLearningRate(a); })) {
    md << (s.cmaes_max_condition > 0.0
               ? "; CMA-ES stops a run once the condition number of C exceeds " + Str(s.cmaes_max_condition) +
                     " (`--cmaes-max-cond`)"
               : std::string("; CMA-ES runs on whatever the condition number of C (`--cmaes-max-cond 0`)"));
  }
  md << ".\n";
  md << "- Learning rate: for each function and each algorithm with a learning rate, every eta_ref in {";
  for (std::size_t i = 0; i < s.lr_refs.size(); ++i) md << (i ? ", " : "") << Str(s.lr_refs[i]);
  md << "} (eta = eta_ref / n) ran on the first seed (" << s.seeds.front()
     << ") only; the one with the lowest final loss is used for all seeds (a diverged trial counts as +inf). "
        "All candidates' losses: `lr_selection.csv`.\n";
  md << "- Wall seconds are those of the whole run, including the loss at the iterate after every iteration "
        "and "
        "(for the cosine) the true gradient, which every algorithm pays alike.\n\n";

  md << "## Final loss\n\nMedian [min, max] of the loss at the last iterate over " << s.seeds.size()
     << " seeds.\n\n";
  TableHeader(md, "function", s.algos);
  for (const auto& func : s.funcs) {
    md << "| " << FuncTitle(func) << " |";
    for (const auto& algo : s.algos) {
      const SummaryRow* r = Find(rows, func, algo);
      if (r == nullptr || r->runs == 0) {
        md << " - |";
        continue;
      }
      md << " " << Short(r->median_loss) << " [" << Short(r->min_loss) << ", " << Short(r->max_loss) << "]";
      if (r->diverged > 0) md << " (" << r->diverged << " diverged)";
      if (r->stopped > 0) md << " (" << r->stopped << " stopped)";
      md << " |";
    }
    md << "\n";
  }
  int stopped = 0;
  for (const auto& r : rows) stopped += r.stopped;
  if (stopped > 0) {
    md << "\nStopped: the strategy ended the run before its budget, CMA-ES once the condition number of C "
          "exceeded "
       << Str(s.cmaes_max_condition)
       << " (`--cmaes-max-cond`, pycma's `tolconditioncov`); the final loss is the one at that point.\n";
  }
  md << "\nBest median per function: ";
  for (std::size_t f = 0; f < s.funcs.size(); ++f) {
    const SummaryRow* best = nullptr;
    for (const auto& algo : s.algos) {
      const SummaryRow* r = Find(rows, s.funcs[f], algo);
      if (r != nullptr && r->runs > 0 && (best == nullptr || r->median_loss < best->median_loss)) best = r;
    }
    md << (f ? "; " : "") << FuncTitle(s.funcs[f]) << ": " << (best ? AlgoTitle(best->algo) : "-");
  }
  md << ".\n\n";

  md << "## Running time (the paper's Table 1)\n\nMean / median wall seconds per run over " << s.seeds.size()
     << " seeds, and below the CPU seconds of the thread that ran it (what the run costs, whatever else "
        "shared the cores).\n\n";
  for (const bool cpu : {false, true}) {
    if (cpu) md << "\nCPU seconds, mean / median:\n\n";
    TableHeader(md, "function", s.algos);
    for (const auto& func : s.funcs) {
      md << "| " << FuncTitle(func) << " |";
      for (const auto& algo : s.algos) {
        const SummaryRow* r = Find(rows, func, algo);
        std::string cell = "-";
        if (r != nullptr && r->runs > 0) {
          cell = cpu ? Seconds(r->mean_cpu_seconds) + " / " + Seconds(r->median_cpu_seconds)
                     : Seconds(r->mean_seconds) + " / " + Seconds(r->median_seconds);
        }
        md << " " << cell << " |";
      }
      md << "\n";
    }
  }

  md << "\n## Learning rates\n\nFinal loss on seed " << s.seeds.front()
     << " for each candidate eta_ref; the chosen one is in bold.\n\n";
  md << "| function | algorithm |";
  for (double lr : s.lr_refs) md << " " << Str(lr) << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < s.lr_refs.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& choice : c.lr_choices) {
    md << "| " << FuncTitle(choice.func) << " | " << AlgoTitle(choice.algo) << " |";
    for (const auto& cand : choice.candidates) {
      const std::string v = Short(cand.final_loss);
      md << " " << (cand.lr_ref == choice.chosen ? "**" + v + "**" : v) << " |";
    }
    md << "\n";
  }
  bool any_all_diverged = false;
  for (const auto& choice : c.lr_choices) any_all_diverged |= choice.all_diverged;
  if (any_all_diverged) md << "\nWhere every candidate diverged, the smallest eta_ref was taken.\n";

  md << "\n## Figures\n\n";
  if (!ctx.figures_drawn) md << "The images were not drawn: " << ctx.figures_note << "\n\n";
  for (const auto& fig : ctx.figures) {
    md << fig.caption << "\n\n";
    md << "![" << fig.name << "](figures/" << fig.name << ".png)\n\n";
    md << "(SVG: `figures/" << fig.name << ".svg`; data and script: `figures/data/" << fig.name
       << "_*.dat`, `figures/" << fig.name << ".gp`.)\n\n";
  }
  md << "## Files\n\n- `summary.csv`: per function and algorithm, median/min/max final loss, median and mean "
        "seconds, chosen learning rate.\n- `lr_selection.csv`: every candidate learning rate's final loss.\n"
        "- `runs/<func>/<algo>-<seed>.csv`: the grid histories (columns of `sges run`); "
        "`runs/<func>/lr-trials/`, "
        "`runs/sphere/variance/`, `runs/sphere/k/`: the other runs.\n";
  WriteFileAtomically(path, md.str());
}

}  // namespace sges::experiments
