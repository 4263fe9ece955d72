#include "sges/rl/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "edited_state.h"
#include "point_env.h"
#include "point_training.h"
#include "same_rows.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/es/factories.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/rollout.h"

namespace sges::rl {
namespace {

using testing::PointEnv;

using testing::PointSges;
using testing::ExpectSameRows;
using testing::PointTrainerOptions;

std::vector<TrainRecord> Train(int threads, std::int64_t iterations, Eigen::VectorXd* weights = nullptr) {
  auto ev = MakeEvaluator(threads);
  return testing::TrainOnPoint(*ev, iterations, weights);
}

TEST(Trainer, SameRunForOneAndTwoThreads) {
  Eigen::VectorXd w1, w2;
  const auto one = Train(1, 20, &w1);
  const auto two = Train(2, 20, &w2);
  testing::ExpectSameRows(one, two);
  EXPECT_EQ(w1, w2);
}

TEST(Trainer, ImprovesTheReturnOnTheToyTask) {
  // Measured (seed 3, 2 threads): the evaluation return goes from -94.6 at iteration 5 to -48.8 at
  // iteration 60, noisily (best -32.9 at 35). Required: a gain of at least 20, under half the measured.
  const auto rows = Train(2, 60);
  ASSERT_GE(rows.size(), 60u);
  EXPECT_GT(rows.back().eval.mean, rows[4].eval.mean + 20.0)
      << "from " << rows[4].eval.mean << " to " << rows.back().eval.mean;
}

TEST(Trainer, CountsOnlyTrainingStepsAndEvaluatesWhenDue) {
  const auto rows = Train(1, 10);
  std::int64_t prev = 0;
  for (const TrainRecord& r : rows) {
    EXPECT_GT(r.timesteps, prev);
    EXPECT_LE(r.timesteps - prev, 16 * 50);  // 16 rollouts of at most 50 steps, evaluation excluded
    prev = r.timesteps;
    EXPECT_EQ(r.eval.episodes > 0, r.iteration % 5 == 0) << r.iteration;
    EXPECT_EQ(r.episodes, 16 * r.iteration);
  }
}

// A strategy's StopReason ends training as a budget does (sep-CMA-ES's condition number here): Done() holds
// from the iteration the reason appears, and with the stop off the same run goes on to its budget.
TEST(Trainer, StrategyStopReasonEndsTraining) {
  const auto run = [](double max_condition, std::string* reason) {
    CmaesOptions o;
    o.seed = 5;
    o.sigma0 = 0.1;
    o.max_condition = max_condition;
    auto ev = MakeEvaluator(1);
    Trainer trainer(std::make_unique<PointEnv>(), std::make_unique<SepCmaes>(Eigen::VectorXd::Zero(8), o),
                    PointTrainerOptions(40), ev.get());
    std::int64_t steps = 0;
    while (!trainer.Done()) {
      EXPECT_TRUE(trainer.StopReason().empty()) << "Done() missed the stop at " << steps;
      trainer.Step();
      ++steps;
    }
    *reason = trainer.StopReason();
    return steps;
  };
  std::string reason;
  EXPECT_EQ(run(0.0, &reason), 40);
  EXPECT_EQ(reason, "");
  // Measured: the variances' ratio is 8.803 after 13 iterations on this task (seed 5), the first above 8;
  // deterministic (seeded), so the iteration is asserted exactly.
  EXPECT_EQ(run(8.0, &reason), 13);
  EXPECT_NE(reason.find("SepCmaes: condition number of C"), std::string::npos) << reason;
  EXPECT_NE(reason.find("> max_condition 8 at iteration 13"), std::string::npos) << reason;
}

// Delegates to a strategy, but its Tell refuses the update of one iteration once, as a Tell does whose
// values' differences overflow (leaving the strategy as it was).
class RefusesOnce : public Strategy {
 public:
  RefusesOnce(std::unique_ptr<Strategy> inner, std::int64_t at) : inner_(std::move(inner)), at_(at) {}
  std::string name() const override { return inner_->name(); }
  int dimension() const override { return inner_->dimension(); }
  const CandidateBatch& Ask() override { return inner_->Ask(); }
  void Tell(std::span<const double> values) override {
    if (inner_->iteration() == at_ && !refused_) {
      refused_ = true;
      throw NonFiniteUpdate("refused at iteration " + std::to_string(at_));
    }
    inner_->Tell(values);
  }
  const Eigen::VectorXd& current() const override { return inner_->current(); }
  std::int64_t iteration() const override { return inner_->iteration(); }
  StrategyInfo info() const override { return inner_->info(); }
  void SaveState(nlohmann::json* state) const override { inner_->SaveState(state); }
  void LoadState(const nlohmann::json& state) override { inner_->LoadState(state); }

 private:
  std::unique_ptr<Strategy> inner_;
  std::int64_t at_;
  bool refused_ = false;
};

// A refused update reaches the caller of Step as the NonFiniteUpdate it is, naming the iteration, and the
// trainer can go on: the next Step runs the iteration again.
TEST(Trainer, ARefusedUpdateThrowsAndTrainingCanGoOn) {
  auto ev = MakeEvaluator(1);
  Trainer trainer(std::make_unique<PointEnv>(), std::make_unique<RefusesOnce>(PointSges(3), 2),
                  PointTrainerOptions(4), ev.get());
  trainer.Step();
  trainer.Step();
  try {
    trainer.Step();
    FAIL() << "no exception";
  } catch (const NonFiniteUpdate& e) {
    EXPECT_EQ(std::string(e.what()), "refused at iteration 2 (the iterate is that of iteration 2)");
  }
  EXPECT_EQ(trainer.strategy().iteration(), 2);
  EXPECT_EQ(trainer.Step().iteration, 3);
  EXPECT_EQ(trainer.Step().iteration, 4);
  EXPECT_TRUE(trainer.Done());
}

TEST(Trainer, SaveLoadContinuesIdentically) {
  auto ev = MakeEvaluator(2);
  const auto a = testing::MakePointTrainer(*ev, 12);
  for (int i = 0; i < 6; ++i) a->Step();
  const auto b = testing::MakePointTrainer(*ev, 12);
  b->LoadState(nlohmann::json::parse(sges::testing::SavedState(*a).dump()));
  std::vector<TrainRecord> ra, rb;
  while (!a->Done()) ra.push_back(a->Step());
  while (!b->Done()) rb.push_back(b->Step());
  testing::ExpectSameRows(ra, rb);
  EXPECT_EQ(a->strategy().current(), b->strategy().current());
}

// Counters and statistics no run produces, edited into a saved state by hand, are refused naming the field
// and value, and the trainer (its strategy included) stays as it was.
TEST(Trainer, LoadStateRefusesValuesNoRunProduces) {
  using sges::testing::Edited;
  using sges::testing::ExpectRefusedAndKept;
  auto ev = MakeEvaluator(1);
  const auto a = testing::MakePointTrainer(*ev, 12);
  for (int i = 0; i < 6; ++i) a->Step();
  const nlohmann::json saved = sges::testing::SavedState(*a);
  const auto b = testing::MakePointTrainer(*ev, 12);
  b->Step();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefusedAndKept(*b, Edited(saved, "/timesteps", -100), "Trainer: saved timesteps = -100 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/episodes", -1), "Trainer: saved episodes = -1 must be >= 0");
  const std::int64_t episodes = saved.at("episodes").get<std::int64_t>();
  ExpectRefusedAndKept(*b, Edited(saved, "/unstable", episodes + 1),
                       "Trainer: saved unstable = " + std::to_string(episodes + 1) +
                           " must be in [0, episodes = " + std::to_string(episodes) + "]");
  ExpectRefusedAndKept(*b, Edited(saved, "/seconds", nan),
                       "Trainer: saved seconds = nan must be a finite number");
  ExpectRefusedAndKept(*b, Edited(saved, "/seconds", -1.0), "Trainer: saved seconds = -1");
  ExpectRefusedAndKept(*b, Edited(saved, "/strategy/iteration", -5),
                       "GradientEs: saved iteration = -5 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/strategy/sampler/alpha", nan),
                       "saved alpha = nan must be in (0, 1)");
  ExpectRefusedAndKept(*b, Edited(saved, "/filter_stat/count", -1),
                       "RunningStat: saved count = -1 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/filter_stat/m2/0", -2.0),
                       "RunningStat: saved m2[0] = -2 must be >= 0");
  ExpectRefusedAndKept(
      *b, Edited(saved, "/filter_stat/mean/2", nan),
      "Trainer: saved filter_stat mean[2] = nan must be finite (a mean of finite observations)");
  ExpectRefusedAndKept(*b, Edited(saved, "/filter_stat/mean/0", -INFINITY),
                       "Trainer: saved filter_stat mean[0] = -inf must be finite");
  ExpectRefusedAndKept(*b, Edited(saved, "/filter_stat/m2/3", nan), "Trainer: saved filter_stat m2[3] = nan");
  ExpectRefusedAndKept(*b, Edited(saved, "/filter_snapshot/std/1", 0.0), "filter: std[1] = 0 must be > 0");
  b->LoadState(Edited(saved, "/unstable", episodes));  // every episode unstable: possible
  nlohmann::json back;
  b->SaveState(&back);
  EXPECT_EQ(back.at("unstable"), episodes);
  b->LoadState(Edited(saved, "/filter_stat/m2/1", INFINITY));  // observations large enough to overflow m2
  b->SaveState(&back);
  EXPECT_EQ(back.at("filter_stat").at("m2").at(1), INFINITY);
}

TEST(Trainer, PolicyJsonRoundTripsAndReplays) {
  auto ev = MakeEvaluator(1);
  Trainer t(std::make_unique<PointEnv>(), PointSges(3), PointTrainerOptions(8), ev.get());
  while (!t.Done()) t.Step();
  const nlohmann::json doc = nlohmann::json::parse(t.PolicyJson({{"algo", "sges"}}).dump());
  const Policy p = Policy::FromJson(doc);
  EXPECT_EQ(p.weights, t.strategy().current());
  EXPECT_EQ(p.filter.mean, t.filter().snapshot().mean);
  const ReturnSummary s = EvaluatePolicy(p, std::make_unique<PointEnv>(), 5, 4, ev.get());
  EXPECT_EQ(s.episodes, 4);
  EXPECT_LE(s.min, s.mean);
  EXPECT_LE(s.mean, s.max);
  EXPECT_GE(s.mean_steps, 1.0);
  EXPECT_LE(s.mean_steps, 50.0);  // PointEnv's episode limit
  // A policy that does not move never leaves PointEnv's region: every episode runs to the limit.
  Policy still = p;
  still.weights.setZero();
  EXPECT_EQ(EvaluatePolicy(still, std::make_unique<PointEnv>(), 5, 4, ev.get()).mean_steps, 50.0);
  nlohmann::json bad = doc;
  bad["weights"] = std::vector<double>(3, 0.0);
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
  bad = doc;
  bad["version"] = 2;
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
}

// What the trainer writes is read back (a std of +inf, for an input that never varied, as null); a std of 0
// or below, or a non-finite mean or weight, is refused naming the field (eval returned garbage with them).
TEST(Trainer, PolicyFromJsonRefusesABadFilterOrWeights) {
  FilterSnapshot filter = FilterSnapshot::Identity(3);
  filter.std[1] = std::numeric_limits<double>::infinity();
  const nlohmann::json written = ToJson(filter);
  EXPECT_TRUE(written.at("std")[1].is_null());
  EXPECT_EQ(FilterFromJson(written, 3).std, filter.std);
  nlohmann::json policy = {{"format", "sges-policy"}, {"version", 1},
                           {"env", "point"},          {"observation_size", 3},
                           {"action_size", 1},        {"weights", std::vector<double>(3, 0.5)},
                           {"filter", written}};
  EXPECT_EQ(Policy::FromJson(policy).filter.std, filter.std);
  auto message = [](const nlohmann::json& doc) {
    try {
      Policy::FromJson(doc);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  nlohmann::json bad = policy;
  bad["filter"]["std"][2] = 0.0;
  EXPECT_EQ(message(bad), "filter: std[2] = 0 must be > 0 (or null for an input that never varied)");
  bad["filter"]["std"][2] = -2.0;
  EXPECT_EQ(message(bad), "filter: std[2] = -2 must be > 0 (or null for an input that never varied)");
  bad["filter"]["std"][2] = std::nan("");
  EXPECT_EQ(message(bad), "filter: std[2] = nan must be > 0 (or null for an input that never varied)");
  bad = policy;
  bad["filter"]["mean"][0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(bad), "filter: mean[0] = inf must be finite");
  bad = policy;
  bad["weights"][1] = std::nan("");
  EXPECT_EQ(message(bad), "weights[1] = nan must be finite");
}

TEST(Trainer, RejectsMismatchedStrategyAndOptions) {
  auto ev = MakeEvaluator(1);
  SgesOptions o;
  o.es.noise_table_size = NoiseTable::kBlockSize;
  o.sampler.subspace_dim = 2;
  o.sampler.warmup = 2;
  EXPECT_THROW(Trainer(std::make_unique<PointEnv>(), MakeSges(Eigen::VectorXd::Zero(9), o),
                       PointTrainerOptions(3), ev.get()),
               std::invalid_argument);
  EXPECT_THROW(Trainer(std::make_unique<PointEnv>(), PointSges(1), TrainerOptions{}, ev.get()),
               std::invalid_argument);
}

// The MLP of TrainerOptions::hidden on the toy task (4 observations, 2 actions).
TrainerOptions MlpOptions(std::int64_t iterations, int hidden, int hidden2 = 0) {
  TrainerOptions t = PointTrainerOptions(iterations);
  t.hidden = hidden;
  t.hidden2 = hidden2;
  return t;
}

std::unique_ptr<Trainer> MlpTrainer(const TrainerOptions& t, Evaluator* ev) {
  const PointEnv env;
  return std::make_unique<Trainer>(std::make_unique<PointEnv>(), PointSges(3, InitialPolicy(env, t)), t, ev);
}

TEST(Trainer, HiddenWidthsMakeTheMlpWithItsParameterCount) {
  EXPECT_EQ(TrainerOptions{}.HiddenLayers(), std::vector<int>{});
  EXPECT_EQ(MlpOptions(1, 8).HiddenLayers(), std::vector<int>{8});
  EXPECT_EQ(MlpOptions(1, 8, 3).HiddenLayers(), (std::vector<int>{8, 3}));
  const PointEnv env;
  EXPECT_EQ(InitialPolicy(env, PointTrainerOptions(1)), Eigen::VectorXd::Zero(8));
  const Eigen::VectorXd start = InitialPolicy(env, MlpOptions(1, 8, 3));
  EXPECT_EQ(start.size(), (8 * 4 + 8) + (3 * 8 + 3) + (2 * 3 + 2));
  EXPECT_EQ(start, PolicyNetwork(4, 2, {8, 3}).InitialParameters(PointTrainerOptions(1).seed));
  auto ev = MakeEvaluator(1);
  const auto trainer = MlpTrainer(MlpOptions(1, 8, 3), ev.get());
  EXPECT_EQ(trainer->network().parameter_count(), start.size());
  EXPECT_EQ(trainer->network().hidden(), (std::vector<int>{8, 3}));
  // A strategy over the linear policy's 8 parameters does not fit the MLP.
  EXPECT_THROW(Trainer(std::make_unique<PointEnv>(), PointSges(3), MlpOptions(1, 8), ev.get()),
               std::invalid_argument);
}

TEST(Trainer, ASecondHiddenLayerNeedsAFirst) {
  Refusal why;
  EXPECT_FALSE(MlpOptions(1, 0, 4).IsValid(&why));
  EXPECT_EQ(why.field, "hidden2");
  EXPECT_EQ(why.value, "4");
  EXPECT_FALSE(MlpOptions(1, -1).IsValid(&why));
  EXPECT_EQ(why.field, "hidden");
  EXPECT_TRUE(MlpOptions(1, 4, 4).IsValid(&why));
}

// An MLP trains (its rows are those of any run: the same for one and two threads) and a saved state
// continues bit-identically; a state of another network is refused.
TEST(Trainer, AnMlpTrainsAndResumesBitIdentically) {
  auto ev1 = MakeEvaluator(1), ev2 = MakeEvaluator(2);
  const TrainerOptions t = MlpOptions(12, 2, 5);
  const auto whole = MlpTrainer(t, ev1.get());
  std::vector<TrainRecord> all;
  while (!whole->Done()) all.push_back(whole->Step());
  EXPECT_NE(whole->strategy().current(), InitialPolicy(PointEnv(), t)) << "the MLP did not move";

  const auto a = MlpTrainer(t, ev2.get());
  std::vector<TrainRecord> resumed;
  for (int i = 0; i < 5; ++i) resumed.push_back(a->Step());
  nlohmann::json state;
  a->SaveState(&state);
  EXPECT_EQ(state.at("hidden"), (std::vector<int>{2, 5}));
  const auto b = MlpTrainer(t, ev2.get());
  b->LoadState(nlohmann::json::parse(state.dump()));
  while (!b->Done()) resumed.push_back(b->Step());
  ExpectSameRows(all, resumed);
  EXPECT_EQ(whole->strategy().current(), b->strategy().current());

  // 4 -> 5 -> 2 has the 37 parameters of 4 -> 2 -> 5 -> 2: (20 + 5) + (10 + 2) = (8 + 2) + (10 + 5) + (10 +
  // 2).
  const auto other = MlpTrainer(MlpOptions(12, 5), ev1.get());
  ASSERT_EQ(other->network().parameter_count(), a->network().parameter_count());
  try {
    other->LoadState(state);
    FAIL() << "accepted the state of another network";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "Trainer: state is for the policy with hidden layers [2, 5], this run's has [5]");
  }
  // A linear run's state has no "hidden", and an MLP run refuses it.
  auto linear = std::make_unique<Trainer>(std::make_unique<PointEnv>(), PointSges(3), PointTrainerOptions(12), ev1.get());
  nlohmann::json linear_state;
  linear->SaveState(&linear_state);
  EXPECT_FALSE(linear_state.contains("hidden"));
  EXPECT_THROW(other->LoadState(linear_state), std::invalid_argument);
}

// An MLP's policy file names its hidden layers and replays as the trainer's own rollouts do; without its
// "hidden" (what a reader of linear policies sees) the weights are refused, not misread.
TEST(Trainer, AnMlpPolicyJsonRoundTripsAndReplays) {
  auto ev = MakeEvaluator(1);
  const auto t = MlpTrainer(MlpOptions(6, 5), ev.get());
  while (!t->Done()) t->Step();
  const nlohmann::json doc = nlohmann::json::parse(t->PolicyJson({{"algo", "sges"}}).dump());
  EXPECT_EQ(doc.at("hidden"), std::vector<int>{5});
  const Policy p = Policy::FromJson(doc);
  EXPECT_EQ(p.hidden, std::vector<int>{5});
  EXPECT_EQ(p.weights, t->strategy().current());
  const ReturnSummary s = EvaluatePolicy(p, std::make_unique<PointEnv>(), 5, 4, ev.get());
  // The same episodes by hand: RunEpisode of the network from the evaluation reset seeds.
  const RolloutObjective seeds(std::make_unique<PointEnv>(), 5);
  PointEnv env;
  RolloutScratch scratch;
  double sum = 0;
  for (std::uint32_t e = 0; e < 4; ++e) {
    sum += RunEpisode(env, p.network(), p.weights, p.filter, seeds.ResetSeed(RolloutMode::kEvaluate, 0, e),
                      50, nullptr, &scratch)
               .total_return;
  }
  EXPECT_EQ(s.episodes, 4);
  EXPECT_DOUBLE_EQ(s.mean, sum / 4);
  nlohmann::json bad = doc;
  bad.erase("hidden");
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
  bad = doc;
  bad["hidden"] = {5, 0};
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
  bad["hidden"] = nlohmann::json::array();
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
  bad["hidden"] = {2.5};
  EXPECT_THROW(Policy::FromJson(bad), std::invalid_argument);
  // A linear run's policy file has no "hidden".
  auto linear = std::make_unique<Trainer>(std::make_unique<PointEnv>(), PointSges(3), PointTrainerOptions(1), ev.get());
  EXPECT_FALSE(linear->PolicyJson({}).contains("hidden"));
}

}  // namespace
}  // namespace sges::rl
