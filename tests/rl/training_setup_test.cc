// Tests of MakeTrainingSetup: what each preset and algorithm gives, and where the values given go.
#include "sges/rl/training_setup.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "sges/core/option_error.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/presets.h"

namespace sges::rl {
namespace {

// A task that only has a name and sizes: MakeTrainingSetup reads nothing else.
class NamedEnv final : public Environment {
 public:
  NamedEnv(std::string name, int obs, int act) : name_(std::move(name)), obs_(obs), act_(act) {}
  std::string name() const override { return name_; }
  int observation_size() const override { return obs_; }
  int action_size() const override { return act_; }
  int max_episode_steps() const override { return 1000; }
  void Reset(std::uint64_t, Eigen::Ref<Eigen::VectorXd> obs) override { obs.setZero(); }
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> obs) override {
    obs.setZero();
    return {};
  }
  std::unique_ptr<Environment> Clone() const override { return std::make_unique<NamedEnv>(*this); }

 private:
  std::string name_;
  int obs_, act_;
};

const NamedEnv kCheetah("HalfCheetah-v2", 17, 6);
const NamedEnv kAnt("Ant-v2", 111, 8);

template <class T>
T Get(const TrainingSetup& s, const std::string& key) {
  return std::get<T>(s.strategy.values.at(key));
}

TEST(TrainingSetup, ThePaperPresetIsTheTasksPresetUnderThePapersAlgorithm) {
  const TrainingSetup s = MakeTrainingSetup(kCheetah, "sges", "paper", 11, {});
  const RlPreset& p = PresetFor("HalfCheetah-v2");
  EXPECT_EQ(s.strategy.algo, "sges");
  EXPECT_EQ(s.strategy.seed, 11u);
  EXPECT_EQ(s.strategy.n, 17 * 6);  // the linear policy
  EXPECT_EQ(s.initial.size(), 17 * 6);
  EXPECT_EQ(Get<std::int64_t>(s, "pop"), p.num_directions);
  EXPECT_EQ(Get<std::int64_t>(s, "elite"), p.num_elite);
  EXPECT_EQ(Get<double>(s, "sigma"), p.sigma);
  EXPECT_EQ(Get<double>(s, "lr"), p.learning_rate);
  EXPECT_EQ(Get<std::int64_t>(s, "k"), p.subspace_dim);
  EXPECT_EQ(Get<std::int64_t>(s, "warmup"), p.warmup);
  EXPECT_EQ(Get<std::string>(s, "normalization"), "exact-norm");
  EXPECT_EQ(Get<bool>(s, "feedback-lag"), false);
  EXPECT_EQ(s.trainer.max_timesteps, p.timesteps);
  EXPECT_EQ(s.trainer.max_iterations, p.iterations);
  EXPECT_EQ(s.trainer.seed, 11u);
  EXPECT_EQ(s.trainer.pair_resets, PairResets::kShared);
}

TEST(TrainingSetup, AuthorsCodeTurnsOnTheirChoicesAndRunsAntWithHalfCheetahsNumbers) {
  const TrainingSetup s = MakeTrainingSetup(kAnt, "sges", "authors-code", 3, {});
  const RlPreset& cheetah = PresetFor("HalfCheetah-v2");
  EXPECT_EQ(Get<bool>(s, "feedback-lag"), true);
  EXPECT_EQ(Get<std::string>(s, "empty-group"), "skip");
  EXPECT_EQ(s.trainer.pair_resets, PairResets::kIndependent);
  EXPECT_EQ(Get<std::int64_t>(s, "pop"), cheetah.num_directions);
  EXPECT_EQ(Get<double>(s, "lr"), cheetah.learning_rate);
  EXPECT_EQ(s.trainer.max_timesteps, PresetFor("Ant-v2").timesteps);
}

TEST(TrainingSetup, ArsIsVanillaEsWithGaussianDirectionsPlainSgdAndAResetPerRollout) {
  const TrainingSetup s = MakeTrainingSetup(kCheetah, "ars", "paper", 3, {});
  EXPECT_EQ(s.strategy.algo, "es");
  EXPECT_EQ(Get<std::string>(s, "step"), "sgd");
  EXPECT_EQ(Get<std::string>(s, "normalization"), "gaussian");
  EXPECT_EQ(s.trainer.pair_resets, PairResets::kIndependent);
  const TrainingSetup es = MakeTrainingSetup(kCheetah, "es", "paper", 3, {});
  EXPECT_EQ(Get<std::string>(es, "step"), "momentum");
  EXPECT_EQ(es.trainer.pair_resets, PairResets::kShared);
}

TEST(TrainingSetup, PresetNoneIsTheSameSmallSettingsForEveryTaskWithOrWithoutAPreset) {
  const NamedEnv own("MyTask", 17, 6);
  for (const Environment* env :
       {static_cast<const Environment*>(&kCheetah), static_cast<const Environment*>(&own)}) {
    SCOPED_TRACE(env->name());
    const TrainingSetup s = MakeTrainingSetup(*env, "sges", "none", 3, {});
    EXPECT_EQ(Get<std::int64_t>(s, "pop"), 8);
    EXPECT_EQ(Get<std::int64_t>(s, "elite"), 0);
    EXPECT_EQ(Get<double>(s, "sigma"), 0.02);
    EXPECT_EQ(Get<double>(s, "lr"), 0.01);
    EXPECT_EQ(Get<std::int64_t>(s, "k"), 4);
    EXPECT_EQ(Get<std::int64_t>(s, "warmup"), 8);  // 2k
    EXPECT_EQ(s.trainer.max_timesteps, 1000000);
    EXPECT_EQ(s.trainer.max_iterations, 0);
  }
  // Tw = 2k of the k given, unless Tw is given.
  EXPECT_EQ(
      Get<std::int64_t>(MakeTrainingSetup(kCheetah, "sges", "none", 3, {{"k", std::int64_t{6}}}), "warmup"),
      12);
  EXPECT_EQ(Get<std::int64_t>(MakeTrainingSetup(kCheetah, "sges", "none", 3, {{"warmup", std::int64_t{9}}}),
                              "warmup"),
            9);
}

TEST(TrainingSetup, GivenValuesGoToTheTrainerOrTheStrategyAndTheHiddenLayersFixN) {
  const TrainingSetup s = MakeTrainingSetup(kCheetah, "sges", "paper", 5,
                                            {{"pop", std::int64_t{20}},
                                             {"timesteps", std::int64_t{5000}},
                                             {"hidden", std::int64_t{16}},
                                             {"seed", std::uint64_t{99}}});
  EXPECT_EQ(Get<std::int64_t>(s, "pop"), 20);
  EXPECT_EQ(s.trainer.max_timesteps, 5000);
  EXPECT_EQ(s.strategy.values.count("timesteps"), 0u);  // the trainer's key is not the strategy's
  EXPECT_EQ(std::get<std::uint64_t>(s.strategy.values.at("seed")), 5u);  // the seed argument's
  EXPECT_EQ(s.trainer.seed, 5u);  // the seed argument, not a given "seed"
  EXPECT_EQ(s.trainer.hidden, 16);
  EXPECT_EQ(s.strategy.n, 17 * 16 + 16 + 16 * 6 + 6);  // W1, b1, W2, b2
  EXPECT_EQ(s.initial.size(), s.strategy.n);
}

TEST(TrainingSetup, RefusesAnUnknownPresetATaskWithoutOneAndARefusedTrainerValue) {
  EXPECT_THROW(MakeTrainingSetup(kCheetah, "sges", "paper-ish", 1, {}), std::invalid_argument);
  EXPECT_THROW(MakeTrainingSetup(NamedEnv("MyTask", 3, 1), "sges", "paper", 1, {}), std::invalid_argument);
  try {
    MakeTrainingSetup(kCheetah, "sges", "paper", 1, {{"eval-every", std::int64_t{0}}});
    FAIL() << "took eval-every 0";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "eval-every");
    EXPECT_EQ(e.value(), "0");
  }
  EXPECT_TRUE(IsTrainingPreset("none"));
  EXPECT_FALSE(IsTrainingPreset("Paper"));
}

}  // namespace
}  // namespace sges::rl
