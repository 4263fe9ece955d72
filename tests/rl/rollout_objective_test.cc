#include "sges/rl/rollout_objective.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "point_env.h"

namespace sges::rl {
namespace {

using testing::PointEnv;

// A policy that steers towards the goal through the observation's goal - x part.
Eigen::VectorXd Steer() {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(8);  // 2 x 4, row-major
  theta(2) = 1.0;
  theta(7) = 1.0;
  return theta;
}

TEST(RolloutObjective, MinimisesTheNegatedReturnOfOneEpisode) {
  RolloutObjective f(std::make_unique<PointEnv>(), 11);
  EXPECT_EQ(f.dimension(), 8);
  EXPECT_EQ(f.max_steps(), 50);  // 0: the task's own limit
  f.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  const double v = f.Evaluate(Steer(), EvalKey{3, 0, 0});
  const EpisodeResult& e = f.batch().records[0].episode;
  EXPECT_EQ(v, -e.total_return);
  EXPECT_EQ(e.steps, 50);
  // The record holds what RunEpisode gives from the same reset.
  RolloutScratch scratch;
  PointEnv env;
  const EpisodeResult direct = RunEpisode(env, Steer(), FilterSnapshot::Identity(4),
                                          f.ResetSeed(RolloutMode::kTrain, 3, 0), 50, nullptr, &scratch);
  EXPECT_EQ(direct.total_return, e.total_return);
  EXPECT_EQ(f.batch().records[0].observed.count(), 50);
}

TEST(RolloutObjective, PairsShareAResetAndEvaluationEpisodesDoNot) {
  RolloutObjective f(std::make_unique<PointEnv>(), 11);
  const Eigen::VectorXd x = Steer();
  f.BeginBatch(4, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  const double a0 = f.Evaluate(x, EvalKey{5, 0, 0});
  const double a1 = f.Evaluate(x, EvalKey{5, 1, 0});
  const double b0 = f.Evaluate(x, EvalKey{5, 2, 1});
  EXPECT_EQ(a0, a1);  // both members of pair 0 start from the same state
  EXPECT_NE(a0, b0);
  EXPECT_NE(a0, f.Evaluate(x, EvalKey{6, 0, 0}));  // another iteration, another start
  // Evaluation episodes are drawn per candidate, from a stream apart from the training pairs'.
  f.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kEvaluate);
  const double e0 = f.Evaluate(x, EvalKey{5, 0, 0});
  const double e1 = f.Evaluate(x, EvalKey{5, 1, 0});
  EXPECT_NE(e0, e1);
  EXPECT_NE(e0, a0);
  EXPECT_EQ(f.batch().records[0].observed.count(), 0);  // nothing recorded in evaluation
  EXPECT_NE(f.ResetSeed(RolloutMode::kTrain, 5, 0), f.ResetSeed(RolloutMode::kEvaluate, 5, 0));
}

// With independent resets the two members of a pair start from different states (their returns under one
// policy differ), each from the reset seed of its own candidate index; evaluation episodes are unchanged.
TEST(RolloutObjective, IndependentResetsGiveEachMemberOfAPairItsOwnStart) {
  RolloutObjective shared(std::make_unique<PointEnv>(), 11);
  RolloutObjective own(std::make_unique<PointEnv>(), 11, 0, PairResets::kIndependent);
  EXPECT_EQ(own.pair_resets(), PairResets::kIndependent);
  const Eigen::VectorXd x = Steer();
  shared.BeginBatch(4, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  own.BeginBatch(4, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  const double a0 = own.Evaluate(x, EvalKey{5, 0, 0});
  const double a1 = own.Evaluate(x, EvalKey{5, 1, 0});
  EXPECT_NE(a0, a1);
  // Candidate c starts where a shared pair of index c does.
  EXPECT_EQ(a0, shared.Evaluate(x, EvalKey{5, 0, 0}));
  EXPECT_EQ(a1, shared.Evaluate(x, EvalKey{5, 2, 1}));
  EXPECT_EQ(own.Evaluate(x, EvalKey{5, 3, 1}), shared.Evaluate(x, EvalKey{5, 0, 3}));
  own.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kEvaluate);
  shared.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kEvaluate);
  EXPECT_EQ(own.Evaluate(x, EvalKey{5, 1, 0}), shared.Evaluate(x, EvalKey{5, 1, 0}));
  // Clones keep the choice.
  own.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  std::unique_ptr<Objective> clone = own.Clone();
  EXPECT_EQ(clone->Evaluate(x, EvalKey{5, 1, 0}), a1);
}

TEST(RolloutObjective, PairResetsNamesRoundTrip) {
  for (PairResets r : {PairResets::kShared, PairResets::kIndependent}) {
    EXPECT_EQ(PairResetsFromString(ToString(r)), r);
  }
  EXPECT_EQ(ToString(PairResets::kIndependent), "independent");
  EXPECT_THROW(PairResetsFromString("paired"), std::invalid_argument);
  EXPECT_THROW(RolloutObjective(std::make_unique<PointEnv>(), 1, 0, static_cast<PairResets>(7)),
               std::invalid_argument);
}

TEST(RolloutObjective, ClonesWriteTheSharedBatch) {
  RolloutObjective f(std::make_unique<PointEnv>(), 11);
  f.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  std::unique_ptr<Objective> g = f.Clone();
  const double v = g->Evaluate(Steer(), EvalKey{1, 1, 0});
  EXPECT_EQ(f.batch().records[1].episode.total_return, -v);
  EXPECT_EQ(f.batch().records[0].episode.steps, 0);  // untouched
}

TEST(RolloutObjective, SideRecordsRoundTrip) {
  for (RolloutMode mode : {RolloutMode::kTrain, RolloutMode::kEvaluate}) {
    RolloutObjective f(std::make_unique<PointEnv>(), 11), g(std::make_unique<PointEnv>(), 11);
    f.BeginBatch(1, FilterSnapshot::Identity(4), mode);
    g.BeginBatch(1, FilterSnapshot::Identity(4), mode);
    f.Evaluate(Steer(), EvalKey{2, 0, 0});
    ASSERT_EQ(f.side_size(), mode == RolloutMode::kTrain ? 4 + 2 * 4 : 3);
    std::vector<double> side(static_cast<size_t>(f.side_size()));
    f.PackSide(0, side.data());
    g.UnpackSide(0, side.data());
    const RolloutRecord &a = f.batch().records[0], &b = g.batch().records[0];
    EXPECT_EQ(a.episode.total_return, b.episode.total_return);
    EXPECT_EQ(a.episode.steps, b.episode.steps);
    EXPECT_EQ(a.episode.unstable, b.episode.unstable);
    EXPECT_EQ(a.observed.count(), b.observed.count());
    if (mode == RolloutMode::kTrain) {
      EXPECT_EQ(a.observed.mean(), b.observed.mean());
      EXPECT_EQ(a.observed.m2(), b.observed.m2());
    }
  }
}

TEST(RolloutObjective, RejectsACandidateOutsideTheBatchAndBadArguments) {
  RolloutObjective f(std::make_unique<PointEnv>(), 11);
  f.BeginBatch(2, FilterSnapshot::Identity(4), RolloutMode::kTrain);
  EXPECT_THROW(f.Evaluate(Steer(), EvalKey{0, 2, 1}), std::logic_error);
  EXPECT_THROW(RolloutObjective(nullptr, 1), std::invalid_argument);
  EXPECT_THROW(RolloutObjective(std::make_unique<PointEnv>(), 1, -1), std::invalid_argument);
}

// A mode cast in from an integer would draw evaluation resets and record nothing, as if evaluating.
TEST(RolloutObjective, ModeOutsideTheEnumIsRefusedNamingTheValue) {
  RolloutObjective f(std::make_unique<PointEnv>(), 11);
  const auto bad = static_cast<RolloutMode>(2);
  try {
    f.BeginBatch(2, FilterSnapshot::Identity(4), bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "RolloutObjective::BeginBatch: mode = 2 is not a RolloutMode (train or evaluate)");
  }
  EXPECT_EQ(f.batch().mode, RolloutMode::kTrain);  // the batch is as it was
  EXPECT_TRUE(f.batch().records.empty());
  EXPECT_THROW(f.ResetSeed(bad, 0, 0), std::invalid_argument);
  EXPECT_NE(f.ResetSeed(RolloutMode::kTrain, 0, 0), f.ResetSeed(RolloutMode::kEvaluate, 0, 0));
}

}  // namespace
}  // namespace sges::rl
