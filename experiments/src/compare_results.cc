#include "sges/experiments/compare_results.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sges::experiments {

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  if (values.size() % 2 == 1) return values[m];
  if (std::isinf(values[m - 1]) || std::isinf(values[m])) return values[m];  // no inf - inf
  return 0.5 * (values[m - 1] + values[m]);
}

std::vector<LrChoice> ChooseLearningRates(const CompareSettings& settings,
                                          const std::vector<RunRecord>& runs) {
  std::vector<LrChoice> choices;
  for (const auto& func : settings.funcs) {
    for (const auto& algo : settings.algos) {
      if (!HasLearningRate(algo)) continue;
      LrChoice choice;
      choice.func = func;
      choice.algo = algo;
      choice.seed = settings.seeds.front();
      for (double lr : settings.lr_refs) {
        for (const auto& r : runs) {
          if (r.spec.kind == RunKind::kLrTrial && r.spec.func == func && r.spec.algo == algo &&
              r.spec.lr_ref == lr) {
            choice.candidates.push_back(
                {lr, r.outcome.diverged() ? std::numeric_limits<double>::infinity() : r.outcome.final_loss,
                 r.outcome.termination});
          }
        }
      }
      const LrCandidate* best = nullptr;
      for (const auto& c : choice.candidates) {
        if (std::isfinite(c.final_loss) && (best == nullptr || c.final_loss < best->final_loss)) best = &c;
      }
      if (best != nullptr) {
        choice.chosen = best->lr_ref;
      } else {
        choice.all_diverged = true;
        choice.chosen = *std::min_element(settings.lr_refs.begin(), settings.lr_refs.end());
      }
      choices.push_back(std::move(choice));
    }
  }
  return choices;
}

const LrChoice* Comparison::Choice(const std::string& func, const std::string& algo) const {
  for (const auto& c : lr_choices) {
    if (c.func == func && c.algo == algo) return &c;
  }
  return nullptr;
}

std::vector<const RunRecord*> Comparison::Select(RunKind kind, const std::string& func,
                                                 const std::string& algo, int k) const {
  std::vector<const RunRecord*> out;
  for (auto seed : settings.seeds) {
    for (const auto& r : runs) {
      if (r.spec.kind == kind && r.spec.func == func && r.spec.algo == algo && r.spec.seed == seed &&
          (k == 0 || r.spec.k == k)) {
        out.push_back(&r);
      }
    }
  }
  return out;
}

std::vector<SummaryRow> Summarize(const Comparison& c) {
  std::vector<SummaryRow> rows;
  for (const auto& func : c.settings.funcs) {
    for (const auto& algo : c.settings.algos) {
      SummaryRow row;
      row.func = func;
      row.algo = algo;
      if (const LrChoice* choice = c.Choice(func, algo)) {
        row.lr_ref = choice->chosen;
        row.lr = choice->chosen / c.settings.dim;
      }
      std::vector<double> losses, seconds, cpu;
      for (const RunRecord* r : c.Select(RunKind::kGrid, func, algo)) {
        losses.push_back(r->outcome.diverged() ? std::numeric_limits<double>::infinity()
                                               : r->outcome.final_loss);
        seconds.push_back(r->outcome.seconds);
        cpu.push_back(r->outcome.cpu_seconds);
        if (r->outcome.diverged()) ++row.diverged;
        if (r->outcome.termination == Termination::kStrategyStopped) ++row.stopped;
      }
      row.runs = static_cast<int>(losses.size());
      if (!losses.empty()) {
        row.median_loss = Median(losses);
        row.min_loss = *std::min_element(losses.begin(), losses.end());
        row.max_loss = *std::max_element(losses.begin(), losses.end());
        row.median_seconds = Median(seconds);
        row.mean_seconds = std::accumulate(seconds.begin(), seconds.end(), 0.0) / seconds.size();
        row.median_cpu_seconds = Median(cpu);
        row.mean_cpu_seconds = std::accumulate(cpu.begin(), cpu.end(), 0.0) / cpu.size();
      }
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace sges::experiments
