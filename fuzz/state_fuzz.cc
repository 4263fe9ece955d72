// libFuzzer target: LoadState, given a saved state with fuzzer-chosen edits, either refuses it
// (std::invalid_argument or a JSON error) and keeps the state it had, or loads a state that can run on: three
// more iterations, whose saved state loads again. The subjects are the strategies (on Sphere; CMA-ES with
// restarts among them), an RL trainer of SGES on a toy task (its filter and counters too), sges run's
// checkpoint (SGES and the run's result, run on by Minimize), and the policy reader (sges eval's input),
// whose accepted policies must evaluate to a finite return. Anything else (a crash, a sanitizer report,
// another exception, a refused state that changed the subject, a loaded one that cannot be saved and loaded
// back) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/point_env.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/restarting_cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/noise_table.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/rl/trainer.h"
#include "sges/strategy.h"

namespace {

constexpr int kN = 6;

std::shared_ptr<const sges::NoiseTable> Table() {
  static const auto table = std::make_shared<const sges::NoiseTable>(7, 4096);
  return table;
}

template <typename Options>
Options EsOptions(sges::StepKind step) {
  Options o;
  o.es.seed = 3;
  o.es.num_directions = 3;
  o.step.kind = step;
  o.step.learning_rate = 0.05;
  return o;
}

// The strategies under test, over n parameters.
std::unique_ptr<sges::Strategy> MakeStrategy(int which, int n) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  switch (which) {
    case 0:
      return sges::MakeVanillaEs(x0, EsOptions<sges::VanillaEsOptions>(sges::StepKind::kAdam), Table());
    case 1: {
      auto o = EsOptions<sges::SgesOptions>(sges::StepKind::kMomentum);
      o.sampler.subspace_dim = 2;
      o.sampler.warmup = 2;
      return sges::MakeSges(x0, o, Table());
    }
    case 2: {
      auto o = EsOptions<sges::GuidedEsOptions>(sges::StepKind::kSgd);
      o.sampler.subspace_dim = 2;
      o.sampler.warmup = 2;
      return sges::MakeGuidedEs(x0, o, Table());
    }
    case 3: {
      auto o = EsOptions<sges::AseboOptions>(sges::StepKind::kSgd);
      o.sampler.subspace_dim = 3;
      o.sampler.warmup = 3;
      o.sampler.min_components = 2;
      return sges::MakeAsebo(x0, o, Table());
    }
    case 4:
    case 5: {
      sges::CmaesOptions o;
      o.seed = 3;
      o.population = 6;
      o.sigma0 = 0.3;
      if (which == 4) return std::make_unique<sges::Cmaes>(x0, o);
      return std::make_unique<sges::SepCmaes>(x0, o);
    }
    case 6:
    case 7: {
      // Restarts: max_condition 1 ends a run at its first measured condition number above 1, so that the
      // saved state holds several runs, and max_restarts bounds their growing populations.
      sges::CmaesOptions o;
      o.seed = 3;
      o.population = 6;
      o.sigma0 = 0.3;
      o.max_condition = 1.0;
      o.restart.restarts = which == 6 ? sges::RestartKind::kIpop : sges::RestartKind::kBipop;
      o.restart.max_restarts = which == 6 ? 3 : 5;
      o.restart.spread = which == 6 ? 0.0 : 0.5;
      return std::make_unique<sges::RestartingCmaes>(
          x0, o, which == 6 ? sges::CmaesModel::kFull : sges::CmaesModel::kSeparable);
    }
  }
  return nullptr;
}
constexpr int kStrategies = 8;

double Sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

void Iterate(sges::Strategy& s, int iterations) {
  Eigen::VectorXd point(s.dimension());
  std::vector<double> values;
  for (int t = 0; t < iterations; ++t) {
    const sges::CandidateBatch& batch = s.Ask();
    values.resize(static_cast<std::size_t>(batch.size()));
    for (int j = 0; j < batch.size(); ++j) {
      batch.Point(j, point);
      values[static_cast<std::size_t>(j)] = Sphere(point);
    }
    try {
      s.Tell(values);
    } catch (const sges::NonFiniteUpdate&) {  // a documented outcome of extreme states: the state is kept
    }
  }
}

// What the fuzzer loads states into and runs.
class Subject {
 public:
  virtual ~Subject() = default;
  virtual void SaveState(nlohmann::json* state) const = 0;
  virtual void LoadState(const nlohmann::json& state) = 0;
  virtual void Run(int iterations) = 0;
};

class StrategySubject final : public Subject {
 public:
  explicit StrategySubject(int which) : strategy_(MakeStrategy(which, kN)) {}
  void SaveState(nlohmann::json* state) const override { strategy_->SaveState(state); }
  void LoadState(const nlohmann::json& state) override { strategy_->LoadState(state); }
  void Run(int iterations) override { Iterate(*strategy_, iterations); }

 private:
  std::unique_ptr<sges::Strategy> strategy_;
};

// SGES training a 4 x 2 linear policy on the point task: short episodes, an evaluation every other
// iteration.
class TrainerSubject final : public Subject {
 public:
  TrainerSubject()
      : trainer_(std::make_unique<sges::rl::testing::PointEnv>(), MakeStrategy(1, 8), Options(),
                 &evaluator_) {}
  void SaveState(nlohmann::json* state) const override { trainer_.SaveState(state); }
  void LoadState(const nlohmann::json& state) override { trainer_.LoadState(state); }
  void Run(int iterations) override {
    for (int t = 0; t < iterations; ++t) {
      try {
        trainer_.Step();
      } catch (const sges::NonFiniteUpdate&) {  // as for the strategies: the state is kept
      }
    }
  }
  const sges::rl::Trainer& trainer() const { return trainer_; }

 private:
  static sges::rl::TrainerOptions Options() {
    sges::rl::TrainerOptions o;
    o.seed = 5;
    o.max_iterations = 1000000;  // never reached: the fuzzer runs a few iterations
    o.eval_every = 2;
    o.eval_episodes = 2;
    o.episode_steps = 20;
    return o;
  }
  sges::SerialEvaluator evaluator_;
  sges::rl::Trainer trainer_;
};

// What sges run checkpoints: SGES's state and the result of Minimize so far (history, best, counters) on
// Sphere with its gradient (the cosine column) and two variance probes per iteration. LoadState takes both or
// neither, and refuses a result the strategy cannot continue, as sges run --resume does.
class RunSubject final : public Subject {
 public:
  RunSubject() : strategy_(MakeStrategy(1, kN)) {}
  void SaveState(nlohmann::json* state) const override {
    nlohmann::json strategy;
    strategy_->SaveState(&strategy);
    *state = {{"strategy", strategy}, {"result", result_ ? sges::ToJson(*result_) : nlohmann::json()}};
  }
  void LoadState(const nlohmann::json& state) override {
    sges::RunResult result = sges::RunResultFromJson(state.at("result"));
    auto strategy = MakeStrategy(1, kN);
    strategy->LoadState(state.at("strategy"));
    sges::CheckContinuation(result, *strategy);
    strategy_ = std::move(strategy);
    result_ = std::move(result);
  }
  void Run(int iterations) override {
    const sges::FunctionObjective f(
        kN, [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x.squaredNorm(); },
        [](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) { g = 2.0 * x; });
    sges::RunOptions run;
    run.max_evaluations = std::numeric_limits<std::int64_t>::max();
    run.max_iterations = strategy_->iteration() + iterations;
    run.variance_repeats = 2;
    sges::SerialEvaluator evaluator;
    result_ = sges::Minimize(*strategy_, f, evaluator, run, result_ ? &*result_ : nullptr);
  }

 private:
  std::unique_ptr<sges::Strategy> strategy_;
  std::optional<sges::RunResult> result_;
};

constexpr int kTrainer = kStrategies;     // the subject number of the trainer
constexpr int kRun = kStrategies + 1;     // sges run's
constexpr int kPolicy = kStrategies + 2;  // the policy reader's
constexpr int kSubjects = kStrategies + 3;

std::unique_ptr<Subject> Make(int which) {
  if (which == kTrainer) return std::make_unique<TrainerSubject>();
  if (which == kRun) return std::make_unique<RunSubject>();
  return std::make_unique<StrategySubject>(which);
}

// The saved states (and the trainer's policy file) the edits start from, each at a point where it has every
// part (a full archive, a filter that has seen observations, ...).
const nlohmann::json& Saved(int which) {
  static std::vector<nlohmann::json> states = [] {
    std::vector<nlohmann::json> all(kSubjects);
    for (int i = 0; i < kPolicy; ++i) {
      auto s = Make(i);
      s->Run(12);
      s->SaveState(&all[static_cast<std::size_t>(i)]);
      if (i == kTrainer) {
        all[kPolicy] = static_cast<const TrainerSubject&>(*s).trainer().PolicyJson(nlohmann::json::object());
      }
    }
    return all;
  }();
  return states[static_cast<std::size_t>(which)];
}

std::vector<std::uint8_t> Bytes(const Subject& s) {
  nlohmann::json state;
  s.SaveState(&state);
  return nlohmann::json::to_cbor(state);  // bit for bit, NaN included
}

// The leaves of a JSON value (numbers, strings, booleans, nulls, empty containers) and its containers, as
// pointers.
void Paths(const nlohmann::json& j, const std::string& at, std::vector<std::string>* out) {
  out->push_back(at);
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) Paths(value, at + "/" + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) Paths(j[i], at + "/" + std::to_string(i), out);
  }
}

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  bool empty() const { return size == 0; }
  std::uint8_t Byte() {
    if (size == 0) return 0;
    --size;
    return *data++;
  }
  std::uint32_t U32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | Byte();
    return v;
  }
  double Double() {
    std::uint64_t bits = static_cast<std::uint64_t>(U32()) << 32 | U32();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
};

nlohmann::json Value(Reader& in, const nlohmann::json& old) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // One line per kind of edit.
  // clang-format off
  switch (in.Byte() % 16) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return kInf;
    case 2: return -kInf;
    case 3: return 0.0;
    case 4: return -1;
    case 5: return static_cast<std::int64_t>(in.U32()) - (1LL << 31);
    case 6: return std::numeric_limits<std::int64_t>::max();
    case 7: return in.Double();
    case 8: return nullptr;
    case 9: return std::string("x");
    case 10: return !old.is_boolean() || !old.get<bool>();
    case 11: return nlohmann::json::array();
    case 12: return old.is_number() ? nlohmann::json(old.get<double>() * 1e300) : nlohmann::json(1e300);
    case 13: return old.is_number() ? nlohmann::json(old.get<double>() + 1) : nlohmann::json(1);
    case 14: return old.is_number() ? nlohmann::json(-old.get<double>()) : nlohmann::json(-0.0);
    default: return old.is_number() ? nlohmann::json(old.get<double>() * 0.5) : nlohmann::json(0.5);
  }
  // clang-format on
}

[[noreturn]] void Finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "state_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Policy::FromJson either refuses the document or returns a policy that evaluates to finite returns on the
// task it fits (any other sizes are refused by EvaluatePolicy).
void CheckPolicy(const nlohmann::json& doc) {
  sges::rl::Policy policy;
  try {
    policy = sges::rl::Policy::FromJson(doc);
  } catch (const std::invalid_argument&) {
    return;
  }
  if (policy.weights.size() != std::int64_t{policy.observation_size} * policy.action_size ||
      policy.filter.mean.size() != policy.observation_size ||
      policy.filter.std.size() != policy.observation_size) {
    Finding("an accepted policy is inconsistent", doc.dump().substr(0, 400));
  }
  sges::SerialEvaluator evaluator;
  sges::rl::ReturnSummary returns;
  try {
    returns =
        sges::rl::EvaluatePolicy(policy, std::make_unique<sges::rl::testing::PointEnv>(), 1, 2, &evaluator);
  } catch (const std::invalid_argument&) {
    if (policy.observation_size == 4 && policy.action_size == 2)
      Finding("an accepted policy of the task's sizes was refused", doc.dump().substr(0, 400));
    return;
  }
  if (!std::isfinite(returns.mean))
    Finding("an accepted policy's return is not finite", std::to_string(returns.mean));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool verbose = std::getenv("STATE_FUZZ_VERBOSE") != nullptr;  // prints the edits
  Reader in{data, size};
  const int which = in.Byte() % kSubjects;
  nlohmann::json state = Saved(which);
  for (int edit = 0; edit < 4 && !in.empty(); ++edit) {
    std::vector<std::string> paths;
    Paths(state, "", &paths);
    const std::string& path = paths[in.U32() % paths.size()];
    if (path.empty()) continue;  // the whole state
    const nlohmann::json::json_pointer pointer(path);
    const std::uint8_t op = in.Byte() % 4;
    if (op == 0) {  // remove the field or element
      nlohmann::json& parent = state[pointer.parent_pointer()];
      if (parent.is_object()) parent.erase(pointer.back());
      if (parent.is_array()) parent.erase(parent.begin() + std::stol(pointer.back()));
    } else if (op == 1 && state[pointer].is_array() && !state[pointer].empty()) {  // lengthen an array
      state[pointer].push_back(state[pointer].back());
    } else {
      state[pointer] = Value(in, state[pointer]);
    }
    if (verbose) {
      const bool gone = !state.contains(pointer);
      std::fprintf(stderr, "subject %d: %s %s %s\n", which, path.c_str(), op == 0 ? "removed" : "->",
                   gone ? "" : state[pointer].dump().substr(0, 200).c_str());
    }
  }
  if (which == kPolicy) {
    CheckPolicy(state);
    return 0;
  }
  // The subject holds a run's state when the edited one arrives, so that keeping it is visible.
  auto s = Make(which);
  s->LoadState(Saved(which));
  const std::vector<std::uint8_t> before = Bytes(*s);
  try {
    s->LoadState(state);
  } catch (const std::invalid_argument&) {
    if (Bytes(*s) != before)
      Finding("a refused state changed the subject", "subject " + std::to_string(which));
    return 0;
  } catch (const nlohmann::json::exception&) {
    if (Bytes(*s) != before)
      Finding("a refused state changed the subject", "subject " + std::to_string(which));
    return 0;
  }
  try {
    s->Run(3);
    nlohmann::json again;
    s->SaveState(&again);
    auto t = Make(which);
    t->LoadState(nlohmann::json::from_cbor(nlohmann::json::to_cbor(again)));
  } catch (const std::exception& e) {
    Finding("a loaded state failed later", e.what());
  }
  return 0;
}
