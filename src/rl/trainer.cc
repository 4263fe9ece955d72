#include "sges/rl/trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>

#include "core/validation.h"
#include "sges/core/finite.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/core/load_or_keep.h"
#include "sges/core/saved_state.h"

namespace sges::rl {
namespace {

using Clock = std::chrono::steady_clock;

// The widest hidden layer accepted: two of them on the largest task stay far below 2^31 parameters.
constexpr double kMaxHiddenWidth = 10000;

// Returns widths as "[64, 64]" ("[]": linear).
std::string WidthsText(const std::vector<int>& widths) {
  std::string text = "[";
  for (std::size_t i = 0; i < widths.size(); ++i) text += (i > 0 ? ", " : "") + Str(widths[i]);
  return text + "]";
}

// Reads a JSON array of integers; throws std::invalid_argument for anything else.
std::vector<int> Widths(const nlohmann::json& doc) {
  if (!doc.is_array()) throw std::invalid_argument("hidden = " + doc.dump() + " must be an array of widths");
  std::vector<int> widths;
  for (const auto& w : doc) widths.push_back(JsonInteger<int>(w));
  return widths;
}

ReturnSummary Summarize(const std::vector<double>& returns) {
  ReturnSummary s;
  s.episodes = static_cast<int>(returns.size());
  if (returns.empty()) return s;
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double r : returns) {
    sum += r;
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  s.mean = sum / returns.size();
  double var = 0;
  for (double r : returns) var += (r - s.mean) * (r - s.mean);
  s.std = std::sqrt(var / returns.size());
  s.min = lo;
  s.max = hi;
  return s;
}

// Evaluates episodes rollouts of theta (no perturbation) in evaluation mode.
ReturnSummary RunEvaluation(RolloutObjective* objective, const Eigen::VectorXd& theta,
                            const FilterSnapshot& filter, std::uint64_t iteration, int episodes,
                            Evaluator* evaluator) {
  objective->BeginBatch(episodes, filter, RolloutMode::kEvaluate);
  CandidateBatch batch;
  batch.center = &theta;
  batch.iteration = iteration;
  batch.directions = {theta.data()};
  for (int e = 0; e < episodes; ++e) {
    batch.direction_of.push_back(0);
    batch.coefficient.push_back(0.0);
    batch.pair_of.push_back(static_cast<std::uint32_t>(e));
  }
  std::vector<double> values(static_cast<size_t>(episodes));
  evaluator->Evaluate(*objective, batch, values);
  std::vector<double> returns;
  for (double v : values) returns.push_back(-v);
  ReturnSummary s = Summarize(returns);
  if (episodes > 0) {
    double steps = 0.0;
    for (const RolloutRecord& r : objective->batch().records) steps += static_cast<double>(r.episode.steps);
    s.mean_steps = steps / episodes;
  }
  return s;
}

}  // namespace

const OptionsDescription<TrainerOptions>& TrainerOptions::Description() {
  using O = TrainerOptions;
  static const auto d =
      OptionsDescription<O>("TrainerOptions")
          .Add(&O::seed, "seed", "seed", "Run seed: the reset noise is a function of it")
          .Add(&O::max_timesteps, "max_timesteps", "timesteps",
               "Training step budget (0: none, --iterations stops the run)", NumberRange::AtLeast(0))
          .Add(&O::max_iterations, "max_iterations", "iterations", "Iteration cap (0: none)",
               NumberRange::AtLeast(0))
          .Add(&O::eval_every, "eval_every", "eval-every", "Evaluate every N iterations",
               NumberRange::AtLeast(1))
          .Add(&O::eval_episodes, "eval_episodes", "eval-episodes", "Evaluation episodes (0: no evaluation)",
               NumberRange::AtLeast(0))
          .Add(&O::episode_steps, "episode_steps", "episode-steps", "Episode step cap (0: the task's, 1000)",
               NumberRange::AtLeast(0))
          .AddChoice(&O::pair_resets, "pair_resets", "pair-resets",
                     "Starts of a pair's two rollouts: shared (one reset seed per pair) or independent (one "
                     "per rollout: the authors' code, ARS)",
                     "PairResets",
                     {{PairResets::kShared, "shared"}, {PairResets::kIndependent, "independent"}})
          .Add(&O::hidden, "hidden", "hidden",
               "Units of the policy's first tanh hidden layer (0: the linear policy a = W z)",
               NumberRange::Closed(0, kMaxHiddenWidth))
          .Add(&O::hidden2, "hidden2", "hidden2",
               "Units of a second tanh hidden layer (0: none; needs --hidden)",
               NumberRange::Closed(0, kMaxHiddenWidth));
  return d;
}

std::vector<int> TrainerOptions::HiddenLayers() const {
  std::vector<int> widths;
  if (hidden > 0) widths.push_back(hidden);
  if (hidden2 > 0) widths.push_back(hidden2);
  return widths;
}

bool TrainerOptions::IsValid(Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (max_timesteps == 0 && max_iterations == 0) {
    return fail("max_timesteps", "0", "needs a max_iterations when it is 0 (the training would never stop)");
  }
  if (hidden2 > 0 && hidden == 0) {
    return fail("hidden2", Str(hidden2), "needs a first hidden layer (hidden > 0)");
  }
  return true;
}

Trainer::Trainer(std::unique_ptr<Environment> env, std::unique_ptr<Strategy> strategy,
                 const TrainerOptions& options, Evaluator* evaluator)
    : objective_(std::move(env), options.seed, options.episode_steps, options.pair_resets,
                 internal::Validated("TrainerOptions", options).HiddenLayers()),
      strategy_(std::move(strategy)),
      options_(options),
      evaluator_(evaluator),
      filter_(objective_.environment().observation_size()),
      rollouts_(std::make_unique<Rollouts>(this)),
      evaluations_(std::make_unique<Evaluations>(this)) {
  if (!strategy_) throw std::invalid_argument("Trainer: strategy is null");
  if (!evaluator_) throw std::invalid_argument("Trainer: evaluator is null");
  if (strategy_->dimension() != objective_.dimension()) {
    throw std::invalid_argument("Trainer: strategy has dimension " + Str(strategy_->dimension()) + ", " +
                                objective_.name() + " needs " + Str(objective_.dimension()));
  }
}

bool Trainer::Done() const {
  return (options_.max_timesteps > 0 && timesteps_ >= options_.max_timesteps) ||
         (options_.max_iterations > 0 && strategy_->iteration() >= options_.max_iterations) ||
         !strategy_->StopReason().empty();
}

// The training side of each batch: its rollouts start from the filter's snapshot, and their observation
// statistics are merged into the filter in candidate order, whatever the threads.
class Trainer::Rollouts : public Observer {
 public:
  explicit Rollouts(Trainer* trainer) : t_(trainer) {}
  std::optional<Stop> OnAsk(const Loop&, const CandidateBatch& batch) override {
    t_->objective_.BeginBatch(batch.size(), t_->filter_.snapshot(), RolloutMode::kTrain);
    return std::nullopt;
  }
  void OnValues(const Loop&, const CandidateBatch& batch, std::span<const double>) override {
    steps = 0;
    returns = 0;
    finite = 0;
    size = batch.size();
    for (const RolloutRecord& r : t_->objective_.batch().records) {
      steps += r.episode.steps;
      t_->unstable_ += r.episode.unstable;
      if (std::isfinite(r.episode.total_return)) {
        returns += r.episode.total_return;
        ++finite;
      }
      t_->filter_.Merge(r.observed);
    }
    t_->filter_.Refresh();
  }
  // Counts the batch once Tell has taken it (before the evaluation, whose due time reads the counts).
  std::optional<Stop> OnIteration(const Loop&) override {
    t_->timesteps_ += steps;
    t_->episodes_ += size;
    return std::nullopt;
  }

  std::int64_t steps = 0;  // of the last batch
  double returns = 0;      // sum of the last batch's finite returns
  int finite = 0;          // how many of them
  int size = 0;            // episodes in the last batch

 private:
  Trainer* t_;
};

// The evaluation episodes after an iteration, when due: every eval_every iterations and after the last.
class Trainer::Evaluations : public Observer {
 public:
  explicit Evaluations(Trainer* trainer) : t_(trainer) {}
  std::optional<Stop> OnIteration(const Loop& loop) override {
    trained = Clock::now();
    summary = {};
    const TrainerOptions& o = t_->options_;
    if (o.eval_episodes > 0 && (t_->Done() || loop.strategy().iteration() % o.eval_every == 0))
      summary = t_->Evaluate(o.eval_episodes);
    return std::nullopt;
  }

  Clock::time_point trained;  // when the iteration's training part ended
  ReturnSummary summary;      // episodes = 0 if none was due

 private:
  Trainer* t_;
};

Trainer::~Trainer() = default;

TrainRecord Trainer::Step() {
  const auto start = Clock::now();
  if (!loop_) {
    // Rollout values pass to Tell as they are (a strategy skips a non-finite pair); the loss at the iterate
    // is not measured (the evaluation episodes are the policy's measure).
    loop_ = std::make_unique<Loop>(*strategy_, objective_, *evaluator_,
                                   LoopSettings{NonFinitePolicy::kSkip, /*record_loss=*/false});
    loop_->Observe(rollouts_.get());
    loop_->Observe(evaluations_.get());
    loop_->Start();
  }
  if (!loop_->Step()) {
    // The loop has no stop rule of its own: only Tell's refusal of a non-finite update ends it.
    const std::string message = loop_->result().message;
    loop_.reset();
    throw NonFiniteUpdate(message);
  }
  TrainRecord row;
  row.iteration = strategy_->iteration();
  row.timesteps = timesteps_;
  row.episodes = episodes_;
  row.train_return_mean = rollouts_->finite > 0 ? rollouts_->returns / rollouts_->finite
                                                : std::numeric_limits<double>::quiet_NaN();
  row.alpha = loop_->result().history.back().alpha;
  row.unstable_episodes = unstable_;
  const double train_seconds = std::chrono::duration<double>(evaluations_->trained - start).count();
  row.steps_per_second = train_seconds > 0 ? rollouts_->steps / train_seconds : 0.0;
  row.eval = evaluations_->summary;
  seconds_ += std::chrono::duration<double>(Clock::now() - start).count();
  row.seconds = seconds_;
  return row;
}

ReturnSummary Trainer::Evaluate(int episodes) {
  return RunEvaluation(&objective_, strategy_->current(), filter_.snapshot(),
                       static_cast<std::uint64_t>(strategy_->iteration()), episodes, evaluator_);
}

nlohmann::json ToJson(const FilterSnapshot& filter) {
  nlohmann::json stds = nlohmann::json::array();
  for (Eigen::Index i = 0; i < filter.std.size(); ++i) {
    stds.push_back(std::isinf(filter.std[i]) ? nlohmann::json(nullptr) : nlohmann::json(filter.std[i]));
  }
  return {{"mean", std::vector<double>(filter.mean.data(), filter.mean.data() + filter.mean.size())},
          {"std", stds}};
}

FilterSnapshot FilterFromJson(const nlohmann::json& doc, int n) {
  const auto mean = doc.at("mean").get<std::vector<double>>();
  const auto& stds = doc.at("std");
  if (static_cast<int>(mean.size()) != n || !stds.is_array() || static_cast<int>(stds.size()) != n) {
    throw std::invalid_argument("filter: mean and std must have " + Str(n) + " entries");
  }
  FilterSnapshot f{Eigen::Map<const Eigen::VectorXd>(mean.data(), n), Eigen::VectorXd(n)};
  // What the trainer writes: a finite mean, and a std of at least 1e-7 or null (+inf: an input that never
  // varied, which the filter turns into 0). A std of 0 or below would scale an input by 1e8 or flip it.
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(f.mean[i]))
      throw std::invalid_argument("filter: mean[" + Str(i) + "] = " + Str(f.mean[i]) + " must be finite");
    f.std[i] = stds[i].is_null() ? std::numeric_limits<double>::infinity() : stds[i].get<double>();
    if (!(f.std[i] > 0.0)) {
      throw std::invalid_argument("filter: std[" + Str(i) + "] = " + Str(f.std[i]) +
                                  " must be > 0 (or null for an input that never varied)");
    }
  }
  return f;
}

Eigen::VectorXd InitialPolicy(const Environment& env, const TrainerOptions& options) {
  const std::vector<int> hidden = internal::Validated("TrainerOptions", options).HiddenLayers();
  return PolicyNetwork(env.observation_size(), env.action_size(), hidden).InitialParameters(options.seed);
}

nlohmann::json Trainer::PolicyJson(const nlohmann::json& extra) const {
  const Eigen::VectorXd& w = strategy_->current();
  nlohmann::json doc = {{"format", "sges-policy"},
                        {"version", 1},
                        {"env", objective_.name()},
                        {"observation_size", objective_.environment().observation_size()},
                        {"action_size", objective_.environment().action_size()},
                        {"iteration", strategy_->iteration()},
                        {"timesteps", timesteps_},
                        {"weights", std::vector<double>(w.data(), w.data() + w.size())},
                        {"filter", ToJson(filter_.snapshot())}};
  // A linear policy's file has no "hidden" (as before MLPs); an MLP's weights do not have the linear
  // count, so a reader that ignores "hidden" refuses them rather than misreading them.
  if (!network().linear()) doc["hidden"] = network().hidden();
  for (auto it = extra.begin(); it != extra.end(); ++it) doc[it.key()] = it.value();
  return doc;
}

void Trainer::SaveState(nlohmann::json* state) const {
  nlohmann::json strategy, stat;
  strategy_->SaveState(&strategy);
  filter_.stat().SaveState(&stat);
  *state = {{"env", objective_.name()},
            {"seed", options_.seed},
            {"strategy", strategy},
            {"filter_stat", stat},
            {"filter_snapshot", ToJson(filter_.snapshot())},
            {"timesteps", timesteps_},
            {"episodes", episodes_},
            {"unstable", unstable_},
            {"seconds", seconds_}};
  if (!network().linear()) (*state)["hidden"] = network().hidden();
}

void Trainer::LoadState(const nlohmann::json& state) {
  LoadOrKeep(
      state, "Trainer", [this](nlohmann::json* backup) { SaveState(backup); },
      [this](const nlohmann::json& s) { LoadStateUnchecked(s); });
}

void Trainer::LoadStateUnchecked(const nlohmann::json& state) {
  if (state.at("env").get<std::string>() != objective_.name()) {
    throw std::invalid_argument("Trainer: state is for " + state.at("env").get<std::string>() + ", not " +
                                objective_.name());
  }
  internal::RequireSavedSeed(state, "Trainer", options_.seed);
  const std::vector<int> hidden = state.contains("hidden") ? Widths(state.at("hidden")) : std::vector<int>{};
  if (hidden != network().hidden()) {
    throw std::invalid_argument("Trainer: state is for the policy with hidden layers " + WidthsText(hidden) +
                                ", this run's has " + WidthsText(network().hidden()));
  }
  const auto timesteps = JsonCounter(state.at("timesteps"));
  const auto episodes = JsonCounter(state.at("episodes"));
  const auto unstable = JsonCounter(state.at("unstable"));
  const double seconds = state.at("seconds").get<double>();
  if (timesteps < 0)
    throw std::invalid_argument("Trainer: saved timesteps = " + Str(timesteps) + " must be >= 0");
  if (episodes < 0)
    throw std::invalid_argument("Trainer: saved episodes = " + Str(episodes) + " must be >= 0");
  // Only training episodes are counted, and each at most once as unstable.
  if (unstable < 0 || unstable > episodes) {
    throw std::invalid_argument("Trainer: saved unstable = " + Str(unstable) +
                                " must be in [0, episodes = " + Str(episodes) + "]");
  }
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) {
    throw std::invalid_argument("Trainer: saved seconds = " + Str(seconds) + " must be a finite number >= 0");
  }
  strategy_->LoadState(state.at("strategy"));
  filter_.mutable_stat().LoadState(state.at("filter_stat"));
  // The filter sees only the observations of steps that did not diverge, which are finite (RunEpisode):
  // their mean is finite, and their m2 a number (+inf if they are large enough to overflow it).
  const RunningStat& stat = filter_.stat();
  RequireFinite("Trainer: saved filter_stat mean",
                {stat.mean().data(), static_cast<std::size_t>(stat.size())},
                " (a mean of finite observations)");
  for (int i = 0; i < stat.size(); ++i) {
    if (std::isnan(stat.m2()[i])) {
      throw std::invalid_argument("Trainer: saved filter_stat m2[" + Str(i) +
                                  "] = nan must be a number (a sum of squares of finite deviations)");
    }
  }
  filter_.set_snapshot(
      FilterFromJson(state.at("filter_snapshot"), objective_.environment().observation_size()));
  timesteps_ = timesteps;
  episodes_ = episodes;
  unstable_ = unstable;
  seconds_ = seconds;
  loop_.reset();  // the next Step starts a loop from the loaded state
}

Policy Policy::FromJson(const nlohmann::json& doc) {
  try {
    if (!doc.is_object() || !doc.contains("format") || doc.at("format") != "sges-policy")
      throw std::invalid_argument(
          "not an sges policy (no \"format\": \"sges-policy\"; sges train writes "
          "one as policy.json)");
    if (JsonInteger<int>(doc.at("version")) != 1) {
      throw std::invalid_argument("policy format version " + Str(JsonInteger<int>(doc.at("version"))) +
                                  " is not supported (expected 1)");
    }
    Policy p;
    p.env = doc.at("env").get<std::string>();
    p.observation_size = JsonInteger<int>(doc.at("observation_size"));
    p.action_size = JsonInteger<int>(doc.at("action_size"));
    if (doc.contains("hidden")) {
      p.hidden = Widths(doc.at("hidden"));
      if (p.hidden.empty() || p.hidden.size() > 2) {
        throw std::invalid_argument("hidden = " + WidthsText(p.hidden) +
                                    " must list one or two layer widths (no \"hidden\": linear)");
      }
      for (int width : p.hidden) {
        if (width < 1 || width > kMaxHiddenWidth)
          throw std::invalid_argument("hidden = " + WidthsText(p.hidden) + ": a width must be in [1, " +
                                      Str(static_cast<int>(kMaxHiddenWidth)) + "]");
      }
    }
    const auto w = doc.at("weights").get<std::vector<double>>();
    if (p.observation_size < 1 || p.action_size < 1) {
      throw std::invalid_argument("observation_size and action_size must be >= 1");
    }
    if (static_cast<std::int64_t>(w.size()) != p.network().parameter_count()) {
      throw std::invalid_argument(
          p.hidden.empty() ? std::string("weights must have observation_size x action_size entries")
                           : "weights must have the " + Str(p.network().parameter_count()) +
                                 " parameters of the network with hidden layers " + WidthsText(p.hidden));
    }
    RequireFinite("weights", w);
    p.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
    p.filter = FilterFromJson(doc.at("filter"), p.observation_size);
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("policy: ") + e.what());
  }
}

ReturnSummary EvaluatePolicy(const Policy& policy, std::unique_ptr<Environment> env, std::uint64_t seed,
                             int episodes, Evaluator* evaluator) {
  if (env->observation_size() != policy.observation_size || env->action_size() != policy.action_size) {
    throw std::invalid_argument("policy sizes " + Str(policy.observation_size) + "/" +
                                Str(policy.action_size) + " do not match " + env->name());
  }
  RolloutObjective objective(std::move(env), seed, 0, PairResets::kShared, policy.hidden);
  return RunEvaluation(&objective, policy.weights, policy.filter, 0, episodes, evaluator);
}

}  // namespace sges::rl
