#include "sges/experiments/compare_runner.h"

#include <time.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sges/core/atomic_file.h"
#include "sges/core/json_integer.h"
#include "sges/eval/evaluator.h"
#include "sges/experiments/progress_meter.h"
#include "sges/history_csv.h"
#include "sges/problems/functions.h"

namespace sges::experiments {

namespace {

// CPU time of the calling thread: a run's own cost, whatever else shares the cores.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

bool RunOutcome::diverged() const {
  return termination == Termination::kNonFiniteValue || !std::isfinite(final_loss);
}

RunOutcome RunOne(const CompareSettings& settings, const RunSpec& spec, const StrategyMaker& make,
                  std::shared_ptr<const NoiseTable> table, const std::atomic<bool>* stop) {
  auto f = MakeBenchmarkFunction(spec.func, settings.dim);
  auto strategy = make(settings, spec, InitialPoint(spec.seed, settings.dim), std::move(table));
  SerialEvaluator evaluator;
  RunOptions run;
  run.max_evaluations = settings.budget;
  run.non_finite = NonFinitePolicy::kStop;
  run.stop_requested = stop;
  if (spec.variance_probe) {
    run.variance_repeats = settings.variance_repeats;
    run.variance_every = settings.variance_every;
  }
  const double cpu_start = ThreadCpuSeconds();
  RunResult result = Minimize(*strategy, *f, evaluator, run);
  const double cpu_seconds = ThreadCpuSeconds() - cpu_start;
  RunOutcome out;
  out.termination = result.termination;
  out.message = result.message;
  out.final_loss = result.termination == Termination::kNonFiniteValue || !std::isfinite(result.final_loss)
                       ? std::numeric_limits<double>::infinity()
                       : result.final_loss;
  out.seconds = result.seconds;
  out.cpu_seconds = cpu_seconds;
  out.iterations = result.iterations;
  out.evaluations = result.evaluations;
  out.history = std::move(result.history);
  return out;
}

std::string OutcomePath(const RunSpec& spec) {
  std::string path = spec.CsvPath();
  return path.substr(0, path.size() - 4) + ".outcome.json";
}

namespace {

// Whether a history read back is the one its record was saved with: one row per iteration from the start
// (row i is iteration i), and a last row that spent the recorded evaluations and reached the recorded loss. A
// run stopped by a NaN or inf spent the evaluations of its last batch without a row for them.
bool HistoryMatches(const RunOutcome& out) {
  const auto& h = out.history;
  if (h.empty() || static_cast<std::int64_t>(h.size()) != out.iterations + 1) return false;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h[i].iteration != static_cast<std::int64_t>(i)) return false;
  }
  const bool stopped_by_value = out.termination == Termination::kNonFiniteValue;
  if (stopped_by_value ? h.back().evaluations > out.evaluations : h.back().evaluations != out.evaluations)
    return false;
  return !std::isfinite(out.final_loss) || h.back().loss == out.final_loss;
}

nlohmann::json SpecJson(const RunSpec& spec) {
  return {{"label", spec.Label()},
          {"kind", ToString(spec.kind)},
          {"lr_ref", spec.lr_ref},
          {"k", spec.k},
          {"variance_probe", spec.variance_probe}};
}

}  // namespace

void SaveOutcome(const std::string& out_dir, const RunSpec& spec, const RunOutcome& outcome) {
  const std::filesystem::path dir(out_dir);
  WriteHistoryCsvFile((dir / spec.CsvPath()).string(), outcome.history);
  // Written second, so that its presence means the history is complete. A loss of +inf (diverged) is null.
  nlohmann::json record = {
      {"spec", SpecJson(spec)},
      {"termination", ToString(outcome.termination)},
      {"message", outcome.message},
      {"final_loss",
       std::isfinite(outcome.final_loss) ? nlohmann::json(outcome.final_loss) : nlohmann::json(nullptr)},
      {"seconds", outcome.seconds},
      {"cpu_seconds", outcome.cpu_seconds},
      {"iterations", outcome.iterations},
      {"evaluations", outcome.evaluations}};
  WriteFileAtomically((dir / OutcomePath(spec)).string(), record.dump(2) + "\n");
}

std::optional<RunOutcome> LoadOutcome(const std::string& out_dir, const RunSpec& spec) {
  const std::filesystem::path dir(out_dir);
  std::ifstream in(dir / OutcomePath(spec));
  if (!in) return std::nullopt;
  try {
    const nlohmann::json record = nlohmann::json::parse(in);
    if (record.at("spec") != SpecJson(spec)) return std::nullopt;
    RunOutcome out;
    const std::string ended = record.at("termination").get<std::string>();
    std::optional<Termination> termination;
    for (Termination t :
         {Termination::kBudgetExhausted, Termination::kMaxIterations, Termination::kTargetReached,
          Termination::kTimeLimit, Termination::kNonFiniteValue, Termination::kStrategyStopped,
          Termination::kStagnation, Termination::kStepTolerance}) {
      if (ended == ToString(t)) termination = t;
    }
    if (!termination) return std::nullopt;
    out.termination = *termination;
    out.message = record.at("message").get<std::string>();
    const auto& loss = record.at("final_loss");
    out.final_loss = loss.is_null() ? std::numeric_limits<double>::infinity() : loss.get<double>();
    out.seconds = record.at("seconds").get<double>();
    out.cpu_seconds = record.at("cpu_seconds").get<double>();
    out.iterations = JsonInteger<std::int64_t>(record.at("iterations"));
    out.evaluations = JsonInteger<std::int64_t>(record.at("evaluations"));
    out.history = ReadHistoryCsvFile((dir / spec.CsvPath()).string());
    if (!HistoryMatches(out)) return std::nullopt;
    return out;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: the run is simply done again
  }
}

std::vector<RunOutcome> RunAll(const CompareSettings& settings, const std::vector<RunSpec>& specs,
                               const StrategyMaker& make,
                               const std::map<std::uint64_t, std::shared_ptr<const NoiseTable>>& tables,
                               const std::string& out_dir, int first_id, ThreadPool* pool,
                               ProgressMeter* progress, const RunAllOptions& options, int* reused) {
  std::vector<RunOutcome> outcomes(specs.size());
  std::vector<bool> pending(specs.size(), true);
  int taken = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::filesystem::create_directories((std::filesystem::path(out_dir) / specs[i].CsvPath()).parent_path());
    if (!options.reuse_saved) continue;
    if (auto saved = LoadOutcome(out_dir, specs[i])) {
      outcomes[i] = std::move(*saved);
      pending[i] = false;
      ++taken;
      if (progress) progress->Finished(first_id + static_cast<int>(i), outcomes[i].seconds);
    }
  }
  if (reused) *reused = taken;
  auto stopped = [&] { return options.stop != nullptr && options.stop->load(); };
  pool->ParallelFor(static_cast<int>(specs.size()), [&](int, int i) {
    if (!pending[i] || stopped()) return;
    const RunSpec& spec = specs[i];
    if (progress) progress->Started(first_id + i, spec.Label());
    std::shared_ptr<const NoiseTable> table;
    if (HasLearningRate(spec.algo)) table = tables.at(spec.seed);
    outcomes[i] = RunOne(settings, spec, make, std::move(table), options.stop);
    if (outcomes[i].termination == Termination::kUserStopped) return;  // unfinished: done again on resume
    SaveOutcome(out_dir, spec, outcomes[i]);
    if (progress) progress->Finished(first_id + i, outcomes[i].seconds);
  });
  return outcomes;
}

}  // namespace sges::experiments
