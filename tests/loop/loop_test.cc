// The Loop and its observers: the order in which observers are called, and the stop rules that Minimize's
// RunOptions add (stagnation, step tolerance) on a scripted strategy whose path is known.
#include "sges/loop/loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/loop/stop_rules.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

// A one-dimensional strategy that walks a given path: its iterate after t iterations is path[t] (the last
// entry from then on), and its one candidate is the iterate itself. On f(x) = x the best value after t
// iterations is path[t] for a decreasing path.
class ScriptedStrategy : public Strategy {
 public:
  explicit ScriptedStrategy(std::vector<double> path) : path_(std::move(path)), x_(1) {
    x_[0] = path_[0];
    batch_.center = &x_;
    batch_.directions = {x_.data()};
    batch_.direction_of = {0};
    batch_.coefficient = {0.0};
    batch_.pair_of = {0};
  }
  std::string name() const override { return "scripted"; }
  int dimension() const override { return 1; }
  const CandidateBatch& Ask() override {
    batch_.iteration = static_cast<std::uint64_t>(t_);
    return batch_;
  }
  void Tell(std::span<const double>) override {
    ++t_;
    x_[0] = path_[std::min(static_cast<std::size_t>(t_), path_.size() - 1)];
  }
  const Eigen::VectorXd& current() const override { return x_; }
  std::int64_t iteration() const override { return t_; }
  StrategyInfo info() const override { return {}; }
  void SaveState(nlohmann::json* state) const override { *state = {{"t", t_}}; }
  void LoadState(const nlohmann::json& state) override { t_ = state.at("t").get<std::int64_t>(); }

 private:
  std::vector<double> path_;
  Eigen::VectorXd x_;
  std::int64_t t_ = 0;
  CandidateBatch batch_;
};

const FunctionObjective kIdentity(1, [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x[0]; });

// Steps of 10 for three iterations, then of 0.5.
std::vector<double> Path() {
  std::vector<double> path = {100, 90, 80, 70};
  for (int i = 1; i <= 20; ++i) path.push_back(70 - 0.5 * i);
  return path;
}

RunResult RunScripted(const RunOptions& run) {
  ScriptedStrategy s(Path());
  SerialEvaluator serial;
  return Minimize(s, kIdentity, serial, run);
}

// Records every hook call as "name:hook:iteration".
class Recorder : public Observer {
 public:
  Recorder(std::string name, std::vector<std::string>* log) : name_(std::move(name)), log_(log) {}
  std::optional<Stop> OnStart(const Loop& loop) override { return Note("start", loop); }
  std::optional<Stop> BeforeIteration(const Loop& loop) override { return Note("before", loop); }
  std::optional<Stop> OnAsk(const Loop& loop, const CandidateBatch&) override { return Note("ask", loop); }
  void OnValues(const Loop& loop, const CandidateBatch&, std::span<const double>) override {
    Note("values", loop);
  }
  void Fill(const Loop& loop, IterationRecord*) override { Note("fill", loop); }
  void OnRow(const Loop& loop, const IterationRecord& row) override {
    log_->push_back(name_ + ":row:" + std::to_string(row.iteration));
  }
  std::optional<Stop> OnIteration(const Loop& loop) override { return Note("iteration", loop); }
  void OnEnd(const Loop& loop) override { Note("end", loop); }

 private:
  std::optional<Stop> Note(const char* hook, const Loop& loop) {
    log_->push_back(name_ + ":" + hook + ":" + std::to_string(loop.strategy().iteration()));
    return std::nullopt;
  }
  std::string name_;
  std::vector<std::string>* log_;
};

TEST(Loop, ObserversSeeEveryIterationInOrder) {
  std::vector<std::string> log;
  Recorder a("a", &log), b("b", &log);
  RunOptions run;
  run.max_iterations = 3;
  run.observers = {&a, &b};
  const RunResult r = RunScripted(run);
  ASSERT_EQ(r.termination, Termination::kMaxIterations);
  std::vector<std::string> expected;
  auto both = [&](const std::string& hook, std::int64_t t) {
    for (const char* name : {"a", "b"})
      expected.push_back(std::string(name) + ":" + hook + ":" + std::to_string(t));
  };
  both("row", 0);
  both("start", 0);
  for (int t = 0; t < 3; ++t) {
    both("before", t);
    both("ask", t);
    both("values", t);
    both("fill", t + 1);  // after Tell: the strategy has completed the iteration
    both("row", t + 1);
    both("iteration", t + 1);
  }
  // Before iteration 3 the iteration limit, earlier in the list, stops the run: a and b are not asked.
  both("end", 3);
  EXPECT_EQ(log, expected);
}

// An observer's stop ends the run at once: the observers after it are not called for that step.
TEST(Loop, TheFirstStopWinsAndEndsTheRun) {
  class StopAt : public Observer {
   public:
    std::optional<Stop> OnIteration(const Loop& loop) override {
      if (loop.strategy().iteration() < 2) return std::nullopt;
      return Stop{Termination::kUserStopped, "enough"};
    }
  } stop;
  std::vector<std::string> log;
  Recorder after("after", &log);
  RunOptions run;
  run.observers = {&stop, &after};
  const RunResult r = RunScripted(run);
  EXPECT_EQ(r.termination, Termination::kUserStopped);
  EXPECT_EQ(r.message, "enough");
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(std::count(log.begin(), log.end(), "after:iteration:2"), 0);
  EXPECT_EQ(std::count(log.begin(), log.end(), "after:iteration:1"), 1);
}

// Best values 100, 90, 80, 70, 69.5, 69, ...: over a window of 2 iterations the improvement is 20, 20,
// 10.5, then 1 after iteration 5, which is no more than the tolerance of 1.
TEST(StagnationRule, StopsWhenTheBestImprovedByNoMoreThanTheToleranceOverTheWindow) {
  RunOptions run;
  run.max_iterations = 20;
  run.stagnation_iterations = 2;
  run.stagnation_tolerance = 1.0;
  const RunResult r = RunScripted(run);
  EXPECT_EQ(r.termination, Termination::kStagnation);
  EXPECT_EQ(r.iterations, 5);
  EXPECT_EQ(r.best_value, 69.0);
  EXPECT_EQ(r.message,
            "the best value went from 70 to 69 over the last 2 iterations, an improvement of no more than "
            "stagnation_tolerance = 1");
  EXPECT_FALSE(IsFailure(r.termination));
  // Just under the improvement of 1 per 2 iterations, the run goes on to its iteration limit.
  run.stagnation_tolerance = 0.99;
  EXPECT_EQ(RunScripted(run).termination, Termination::kMaxIterations);
  // A window of 1 iteration: the first step of 0.5 is no improvement above 0.6.
  run.stagnation_iterations = 1;
  run.stagnation_tolerance = 0.6;
  const RunResult one = RunScripted(run);
  EXPECT_EQ(one.termination, Termination::kStagnation);
  EXPECT_EQ(one.iterations, 4);
  // Off by default.
  run = {};
  run.max_iterations = 20;
  EXPECT_EQ(RunScripted(run).termination, Termination::kMaxIterations);
}

// The window starts anew in a continued run: a resumed run stagnates after as many of its own iterations.
TEST(StagnationRule, CountsTheIterationsOfThisRun) {
  ScriptedStrategy s(std::vector<double>{5.0});  // never moves
  SerialEvaluator serial;
  RunOptions run;
  run.max_iterations = 2;
  const RunResult first = Minimize(s, kIdentity, serial, run);
  run.max_iterations = 0;
  run.stagnation_iterations = 3;
  const RunResult second = Minimize(s, kIdentity, serial, run, &first);
  EXPECT_EQ(second.termination, Termination::kStagnation);
  EXPECT_EQ(second.iterations, 5);
}

// Steps of 10, 10, 10, then 0.5: a tolerance of 0.6 stops after the 4th iteration; one of 0.5 does not
// (the step must be below it).
TEST(StepTolerance, StopsAfterAStepBelowTheTolerance) {
  RunOptions run;
  run.max_iterations = 10;
  run.step_tolerance = 0.6;
  const RunResult r = RunScripted(run);
  EXPECT_EQ(r.termination, Termination::kStepTolerance);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_EQ(r.final_x[0], 69.5);
  EXPECT_EQ(r.message, "iteration 3 moved the iterate by 0.5, below step_tolerance = 0.6");
  EXPECT_FALSE(IsFailure(r.termination));
  run.step_tolerance = 0.5;
  EXPECT_EQ(RunScripted(run).termination, Termination::kMaxIterations);
  run.step_tolerance = 10.5;  // the first step is below it
  EXPECT_EQ(RunScripted(run).iterations, 1);
}

// With a real strategy on the Sphere the steps shrink with the gradient, and the step tolerance ends the run
// long before its budget.
TEST(StepTolerance, EndsAConvergingRunBeforeItsBudget) {
  const Sphere f(10);
  VanillaEsOptions o;
  o.es.num_directions = 10;
  o.es.sigma = 0.001;
  o.step.learning_rate = 0.1;
  RunOptions run;
  run.max_evaluations = 1'000'000;
  run.step_tolerance = 1e-3;
  const RunResult r = Minimize(f, MakeVanillaEs(Eigen::VectorXd::Ones(10), o), run);
  EXPECT_EQ(r.termination, Termination::kStepTolerance);
  EXPECT_LT(r.evaluations, run.max_evaluations);
}

TEST(RunOptions, RefusesBadStagnationAndStepToleranceNamingTheField) {
  const double inf = std::numeric_limits<double>::infinity();
  auto why_of = [](const RunOptions& run) {
    std::string why;
    EXPECT_FALSE(run.IsValid(&why));
    return why;
  };
  RunOptions run;
  run.stagnation_iterations = -1;
  EXPECT_EQ(why_of(run), "stagnation_iterations = -1 must be >= 0 (0: off)");
  run = {};
  run.stagnation_tolerance = -0.5;
  EXPECT_EQ(why_of(run), "stagnation_tolerance = -0.5 must be a finite number >= 0");
  run.stagnation_tolerance = inf;
  EXPECT_EQ(why_of(run), "stagnation_tolerance = inf must be a finite number >= 0");
  run = {};
  run.step_tolerance = std::nan("");
  EXPECT_EQ(why_of(run), "step_tolerance = nan must be a finite number >= 0 (0: off)");
  run.step_tolerance = -1.0;
  EXPECT_EQ(why_of(run), "step_tolerance = -1 must be a finite number >= 0 (0: off)");
  run = {};
  run.observers = {nullptr};
  EXPECT_EQ(why_of(run), "observers[0] is null");
}

}  // namespace
}  // namespace sges
