#include "sges/session/resume_budget.h"

#include <gtest/gtest.h>

#include "sges/session/session_error.h"

namespace sges {
namespace {

RunResult Spent(std::int64_t evaluations, std::int64_t iterations) {
  RunResult r;
  r.evaluations = evaluations;
  r.iterations = iterations;
  return r;
}

const nlohmann::json kBefore = {{"budget", 1000.0}, {"max-iterations", 0}};

TEST(ResumeOfRun, AnUnfinishedRunGoesOnAndIsRefusedABudgetItHasPassed) {
  EXPECT_FALSE(ResumeOfRun(Spent(400, 4), "user_stopped", kBefore, kBefore, "d").complete);
  EXPECT_FALSE(ResumeOfRun(Spent(400, 4), "not_run", kBefore, kBefore, "d").complete);
  try {
    ResumeOfRun(Spent(400, 4), "user_stopped", kBefore, {{"budget", 100.0}, {"max-iterations", 0}}, "d");
    ADD_FAILURE() << "not refused";
  } catch (const SessionError& e) {
    EXPECT_STREQ(e.what(), "--budget: 100 is below the 400 evaluations the run in d has already spent");
  }
  EXPECT_THROW(
      ResumeOfRun(Spent(400, 4), "not_run", kBefore, {{"budget", 1000.0}, {"max-iterations", 3}}, "d"),
      SessionError);
}

TEST(ResumeOfRun, AFinishedRunGoesOnOnlyIfTheBudgetItEndedOnGrew) {
  const nlohmann::json more = {{"budget", 2000.0}, {"max-iterations", 0}};
  EXPECT_FALSE(ResumeOfRun(Spent(1000, 10), "budget_exhausted", kBefore, more, "d").complete);
  const ResumeVerdict same = ResumeOfRun(Spent(1000, 10), "budget_exhausted", kBefore, kBefore, "d");
  EXPECT_TRUE(same.complete);
  EXPECT_EQ(same.message,
            "d is already complete (budget_exhausted); to run on, resume with a larger --budget");
  EXPECT_TRUE(ResumeOfRun(Spent(1000, 10), "target_reached", kBefore, more, "d").complete);
  const nlohmann::json limited = {{"budget", 1000.0}, {"max-iterations", 10}};
  EXPECT_FALSE(ResumeOfRun(Spent(500, 10), "max_iterations", limited, kBefore, "d").complete);
  EXPECT_TRUE(ResumeOfRun(Spent(500, 10), "max_iterations", limited, limited, "d").complete);
}

TEST(ResumeOfTraining, AFinishedTrainingIsCompleteAndAnUnfinishedOneRefused) {
  const nlohmann::json before = {{"timesteps", 1000}, {"iterations", 0}};
  const ResumeVerdict done = ResumeOfTraining({1200, 6, ""}, before, 1000, 0, "d");
  EXPECT_TRUE(done.complete);
  EXPECT_EQ(
      done.message,
      "d is already complete (1200 timesteps, 6 iterations); to train on, resume with a larger --timesteps "
      "or --iterations");
  EXPECT_EQ(ResumeOfTraining({300, 2, "condition"}, before, 200, 0, "d").message,
            "d is already complete (300 timesteps, 2 iterations): condition");
  EXPECT_THROW(ResumeOfTraining({300, 2, ""}, before, 200, 0, "d"), SessionError);
}

}  // namespace
}  // namespace sges
