// Tests of RestartingCmaes: IPOP's doubling populations under a shared budget, BIPOP's regimes and their
// formulas, the first run being the run without restarts, save/load after a restart, and the refusals.
#include "sges/cmaes/restarting_cmaes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmaes_test_util.h"
#include "edited_state.h"
#include "refusal.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

using testing::RunOn;
using testing::SameCandidates;
using testing::Values;

// Restarts of kind on Rastrigin's wide basins: sigma0 = 2 (the literature's, for [-5, 5]^n).
CmaesOptions Options(RestartKind kind, std::uint64_t seed = 11) {
  CmaesOptions o;
  o.seed = seed;
  o.sigma0 = 2.0;
  o.restart.restarts = kind;
  return o;
}

// Expects the runs to chain up: each starts where the one before ended, spends population * iterations
// evaluations, and every one but the last has the rule that ended it.
void ExpectChained(const std::vector<RestartRun>& runs, std::int64_t iterations) {
  std::int64_t first = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    SCOPED_TRACE("run " + std::to_string(r));
    EXPECT_EQ(runs[r].restart, static_cast<int>(r));
    EXPECT_EQ(runs[r].first_iteration, first);
    EXPECT_EQ(runs[r].evaluations, runs[r].population * runs[r].iterations);
    EXPECT_EQ(runs[r].stop.empty(), r + 1 == runs.size()) << runs[r].stop;
    first += runs[r].iterations;
  }
  EXPECT_EQ(first, iterations);
}

TEST(RestartingCmaes, IpopDoublesThePopulationAtEachRestartAndSharesTheBudget) {
  const int n = 5;
  Rastrigin f(n);
  const std::int64_t budget = 60000;
  for (CmaesModel model : {CmaesModel::kFull, CmaesModel::kSeparable}) {
    RestartingCmaes ipop(InitialPoint(11, n), Options(RestartKind::kIpop), model);
    const RunResult result = RunOn(ipop, f, budget);
    const std::vector<RestartRun>& runs = ipop.runs();
    ASSERT_GE(runs.size(), 4u) << "too few restarts to see the doubling";
    EXPECT_EQ(runs[0].regime, RestartRegime::kFirst);
    EXPECT_EQ(runs[0].population, 8);  // 4 + floor(3 ln 5)
    for (std::size_t r = 1; r < runs.size(); ++r) {
      EXPECT_EQ(runs[r].regime, RestartRegime::kLarge);
      EXPECT_EQ(runs[r].population, 2 * runs[r - 1].population) << "restart " << r;
      EXPECT_EQ(runs[r].sigma0, 2.0);
    }
    EXPECT_EQ(ipop.model().parameters().lambda, runs.back().population);
    ExpectChained(runs, result.iterations);
    // The budget is shared: the runs' evaluations add up to the run's, which ends when the current run's
    // next batch no longer fits.
    std::int64_t spent = 0;
    for (const RestartRun& r : runs) spent += r.evaluations;
    EXPECT_EQ(spent, result.evaluations);
    EXPECT_LE(result.evaluations, budget);
    EXPECT_GT(result.evaluations + runs.back().population, budget);
    EXPECT_EQ(result.termination, Termination::kBudgetExhausted);
  }
}

TEST(RestartingCmaes, RestartsStartAtX0OrWithinTheSpreadAndNumberTheirBatchesOnward) {
  const int n = 4;
  Rastrigin f(n);
  const Eigen::VectorXd x0 = InitialPoint(5, n);
  for (double spread : {0.0, 3.0}) {
    CmaesOptions o = Options(RestartKind::kIpop, 5);
    o.restart.spread = spread;
    RestartingCmaes ipop(x0, o, CmaesModel::kFull);
    std::vector<Eigen::VectorXd> starts;
    while (ipop.runs().size() < 4) {
      const std::size_t before = ipop.runs().size();
      const CandidateBatch& batch = ipop.Ask();
      EXPECT_EQ(batch.iteration, static_cast<std::uint64_t>(ipop.iteration()));
      ipop.Tell(Values(batch, f));
      if (ipop.runs().size() > before) {
        starts.push_back(ipop.current());
        EXPECT_EQ(ipop.model().iteration(), 0);
        EXPECT_EQ(ipop.model().sigma(), 2.0);
      }
    }
    ASSERT_EQ(starts.size(), 3u);
    for (const Eigen::VectorXd& s : starts) {
      if (spread == 0.0) {
        EXPECT_TRUE(s == x0);
      } else {
        EXPECT_FALSE(s == x0);
        EXPECT_LE((s - x0).lpNorm<Eigen::Infinity>(), spread);
      }
    }
    if (spread > 0.0) {
      EXPECT_FALSE(starts[0] == starts[1]);  // a new point for each restart
    }
  }
}

// Until its first restart, a run with restarts is the run without them (run 0 has its seed, population and
// sigma0); the row of the restart's iteration shows the new run's starting point.
TEST(RestartingCmaes, TheFirstRunIsTheRunWithoutRestarts) {
  const int n = 5;
  Rastrigin f(n);
  const CmaesOptions with = Options(RestartKind::kBipop, 3);
  CmaesOptions without = with;
  without.restart = RestartOptions{};
  RestartingCmaes bipop(InitialPoint(3, n), with, CmaesModel::kFull);
  Cmaes plain(InitialPoint(3, n), without);
  const RunResult restarted = RunOn(bipop, f, 20000);
  const RunResult single = RunOn(plain, f, 20000);
  ASSERT_GE(bipop.runs().size(), 2u);
  const std::int64_t restart = bipop.runs()[1].first_iteration;
  ASSERT_GT(restart, 10);
  for (std::int64_t t = 0; t < restart; ++t) {
    EXPECT_TRUE(restarted.history[t].SameAs(single.history[t])) << "row " << t;
  }
  EXPECT_EQ(restarted.history[restart].loss, f.Evaluate(InitialPoint(3, n), EvalKey{}));
}

TEST(RestartingCmaes, BipopSmallPopulationAndSigmaFollowTheFormulas) {
  // lambda_s = floor(lambda_def (lambda_l / (2 lambda_def))^(u^2)), sigma_s = sigma0 10^(-2 u).
  EXPECT_EQ(RestartingCmaes::SmallPopulation(10, 80, 0.0), 10);
  EXPECT_EQ(RestartingCmaes::SmallPopulation(10, 80, 1.0), 40);
  EXPECT_EQ(RestartingCmaes::SmallPopulation(10, 80, 0.5), 14);    // 10 * 4^0.25 = 14.14
  EXPECT_EQ(RestartingCmaes::SmallPopulation(10, 20, 0.9), 10);    // lambda_l = 2 lambda_def: lambda_def
  EXPECT_EQ(RestartingCmaes::SmallPopulation(12, 768, 0.75), 84);  // 12 * 32^(9/16) = 12 * 2^(45/16) = 84.3
  EXPECT_EQ(RestartingCmaes::SmallPopulation(2, 3, 0.99), 2);      // at least 2, below lambda_def for f < 2
  EXPECT_DOUBLE_EQ(RestartingCmaes::SmallSigma0(2.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(RestartingCmaes::SmallSigma0(2.0, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(RestartingCmaes::SmallSigma0(2.0, 1.0), 0.02);
  // Two uniform numbers per restart, from the seed and the restart's index.
  const auto a = RestartingCmaes::BipopDraws(7, 2);
  EXPECT_EQ(a, RestartingCmaes::BipopDraws(7, 2));
  EXPECT_NE(a, RestartingCmaes::BipopDraws(7, 3));
  EXPECT_NE(a, RestartingCmaes::BipopDraws(8, 2));
  for (double u : a) EXPECT_TRUE(u >= 0.0 && u < 1.0) << u;
}

TEST(RestartingCmaes, BipopRunsTheRegimeWithFewerEvaluationsNext) {
  const int n = 5;
  Rastrigin f(n);
  for (std::uint64_t seed : {1u, 2u}) {
    RestartingCmaes bipop(InitialPoint(seed, n), Options(RestartKind::kBipop, seed), CmaesModel::kFull);
    const RunResult result = RunOn(bipop, f, 150000);
    const std::vector<RestartRun>& runs = bipop.runs();
    ExpectChained(runs, result.iterations);
    ASSERT_GE(runs.size(), 5u);
    EXPECT_EQ(runs[0].regime, RestartRegime::kFirst);
    EXPECT_EQ(runs[1].regime, RestartRegime::kLarge);  // a tie (0 and 0): the large regime
    std::int64_t large = 0, small = 0;
    int large_runs = 0, small_runs = 0;
    const RestartRun* latest_large = nullptr;
    for (std::size_t r = 1; r < runs.size(); ++r) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", restart " + std::to_string(r));
      const RestartRun& run = runs[r];
      EXPECT_EQ(run.regime, small < large ? RestartRegime::kSmall : RestartRegime::kLarge);
      if (run.regime == RestartRegime::kLarge) {
        ++large_runs;
        EXPECT_EQ(run.population, 8 << large_runs);  // lambda_def 2^k for the k-th large run
        EXPECT_EQ(run.sigma0, 2.0);
        EXPECT_EQ(run.max_evaluations, 0);
        large += run.evaluations;
        latest_large = &run;
      } else {
        ++small_runs;
        const auto u = RestartingCmaes::BipopDraws(seed, static_cast<int>(r));
        EXPECT_EQ(run.population, RestartingCmaes::SmallPopulation(8, latest_large->population, u[0]));
        EXPECT_EQ(run.sigma0, RestartingCmaes::SmallSigma0(2.0, u[1]));
        EXPECT_EQ(run.max_evaluations, latest_large->evaluations / 2);
        EXPECT_LT(run.evaluations, run.max_evaluations + run.population);  // stopped at its own budget
        small += run.evaluations;
      }
    }
    EXPECT_GE(small_runs, 2);
    EXPECT_GE(large_runs, 2);
  }
}

TEST(RestartingCmaes, MaxRestartsEndsTheRunWithTheStrategysStop) {
  const int n = 4;
  Rastrigin f(n);
  CmaesOptions o = Options(RestartKind::kIpop);
  o.restart.max_restarts = 2;
  RestartingCmaes ipop(InitialPoint(2, n), o, CmaesModel::kFull);
  const RunResult result = RunOn(ipop, f, 1'000'000);
  EXPECT_EQ(result.termination, Termination::kStrategyStopped);
  ASSERT_EQ(ipop.runs().size(), 3u);
  EXPECT_NE(result.message.find("ipop-cmaes: run 2 stopped ("), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("), no restart: max_restarts = 2 done"), std::string::npos) << result.message;
  EXPECT_EQ(ipop.StopReason(), result.message);
}

// A state saved after restarts, in the middle of a run, continues bit-identically, through JSON text too.
TEST(RestartingCmaes, SaveAndLoadAfterARestartContinuesBitIdentically) {
  const int n = 5;
  Rastrigin f(n);
  for (RestartKind kind : {RestartKind::kIpop, RestartKind::kBipop}) {
    for (CmaesModel model : {CmaesModel::kFull, CmaesModel::kSeparable}) {
      const CmaesOptions o = Options(kind, 9);
      RestartingCmaes straight(InitialPoint(9, n), o, model);
      while (straight.runs().size() < 3 || straight.model().iteration() < 7) {
        straight.Tell(Values(straight.Ask(), f));
      }
      RestartingCmaes resumed(Eigen::VectorXd::Zero(n), o, model);
      resumed.LoadState(nlohmann::json::parse(testing::SavedState(straight).dump()));
      EXPECT_EQ(resumed.iteration(), straight.iteration());
      EXPECT_EQ(resumed.runs().size(), straight.runs().size());
      testing::ExpectSameBaseState(resumed.model(), straight.model());
      // On through two more restarts.
      const std::size_t until = straight.runs().size() + 2;
      while (straight.runs().size() < until) {
        const CandidateBatch& a = straight.Ask();
        const CandidateBatch& b = resumed.Ask();
        ASSERT_TRUE(SameCandidates(a, b)) << "iteration " << straight.iteration();
        ASSERT_EQ(a.iteration, b.iteration);
        straight.Tell(Values(a, f));
        resumed.Tell(Values(b, f));
      }
      EXPECT_EQ(nlohmann::json::to_cbor(testing::SavedState(straight)),
                nlohmann::json::to_cbor(testing::SavedState(resumed)));
    }
  }
}

TEST(RestartingCmaes, LoadStateRefusesRunsThatDoNotFollowAndKeepsItsState) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 4;
  Rastrigin f(n);
  const CmaesOptions o = Options(RestartKind::kBipop, 4);
  RestartingCmaes a(InitialPoint(4, n), o, CmaesModel::kFull);
  while (a.runs().size() < 4 || a.model().iteration() < 3) a.Tell(Values(a.Ask(), f));
  const nlohmann::json saved = testing::SavedState(a);
  RestartingCmaes b(InitialPoint(4, n), o, CmaesModel::kFull);
  testing::Iterate(b, f, 5);
  ExpectRefusedAndKept(b, Edited(saved, "/runs/1/population", 17), "saved run 1 is not the run");
  ExpectRefusedAndKept(b, Edited(saved, "/runs/1/regime", "small"), "saved run 1 is not the run");
  ExpectRefusedAndKept(b, Edited(saved, "/runs/2/sigma0", 1.5), "saved run 2 is not the run");
  ExpectRefusedAndKept(b, Edited(saved, "/runs/1/evaluations", 3), "evaluations = population * iterations");
  ExpectRefusedAndKept(b, Edited(saved, "/runs/1/stop", ""), "a stop for every run but the last");
  ExpectRefusedAndKept(b, Edited(saved, "/runs/0/first_iteration", 1), "expected first_iteration 0");
  ExpectRefusedAndKept(b, Edited(saved, "/iteration", 1), "the runs add up to");
  ExpectRefusedAndKept(b, Edited(saved, "/stop_rules/iterations", 0), "RestartStopRules: saved iterations");
  ExpectRefusedAndKept(b, Edited(saved, "/strategy", "ipop-cmaes"), "state is of strategy 'ipop-cmaes'");
  ExpectRefusedAndKept(b, Edited(saved, "/runs", nlohmann::json::array()), "non-empty list");
  CmaesOptions capped = o;
  capped.restart.max_restarts = 2;
  RestartingCmaes c(InitialPoint(4, n), capped, CmaesModel::kFull);
  ExpectRefusedAndKept(c, saved, "saved run 3 cannot follow the runs before it (no restart: max_restarts");
}

TEST(RestartingCmaes, OptionsAreRefusedNamingTheField) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  auto refusal = [&](const CmaesOptions& o) {
    try {
      RestartingCmaes s(x0, o, CmaesModel::kFull);
    } catch (const OptionError& e) {
      return Refusal{e.field(), e.key(), e.value(), e.reason()};
    }
    return Refusal{};
  };
  CmaesOptions o = Options(RestartKind::kIpop);
  o.restart.increase_factor = 1.0;
  EXPECT_TRUE(sges_test::IsRefusal(refusal(o), "restart.increase_factor", "1", "must be a finite number > 1",
                                   "restart-factor"));
  o = Options(RestartKind::kBipop);
  o.restart.max_restarts = -1;
  EXPECT_TRUE(sges_test::IsRefusal(refusal(o), "restart.max_restarts", "-1",
                                   "must be >= 1 (or 0 for until the budget is spent)", "max-restarts"));
  o = Options(RestartKind::kIpop);
  o.restart.spread = -0.5;
  EXPECT_TRUE(sges_test::IsRefusal(refusal(o), "restart.spread", "-0.5", "must be a finite number >= 0",
                                   "restart-spread"));
  o.restart.restarts = static_cast<RestartKind>(7);
  EXPECT_TRUE(sges_test::IsRefusal(refusal(o), "restart.restarts", "7",
                                   "is not a RestartKind (none, ipop or bipop)", "restarts"));
  // The other fields do nothing without restarts: refused, not ignored.
  o = CmaesOptions{};
  o.restart.max_restarts = 3;
  EXPECT_FALSE(o.IsValid());
  Refusal why;
  o.IsValid(&why);
  EXPECT_TRUE(sges_test::IsRefusal(why, "restart.max_restarts", "3",
                                   "has no effect with restarts = none (give restarts = ipop or bipop)",
                                   "max-restarts"));
  // RestartingCmaes restarts; Cmaes and SepCmaes do not.
  EXPECT_TRUE(sges_test::IsRefusal(refusal(CmaesOptions{}), "restart.restarts", "none",
                                   "must be ipop or bipop for RestartingCmaes", "restarts"));
  try {
    Cmaes plain(x0, Options(RestartKind::kIpop));
    ADD_FAILURE() << "Cmaes took restarts = ipop";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "restart.restarts");
    EXPECT_EQ(e.value(), "ipop");
  }
  EXPECT_THROW(SepCmaes(x0, Options(RestartKind::kBipop)), OptionError);
}

TEST(RestartingCmaes, MakeCmaesRestartsOnlyWhenAsked) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(MakeCmaes(x0, CmaesOptions{})->name(), "cmaes");
  EXPECT_EQ(MakeSepCmaes(x0, CmaesOptions{})->name(), "sep-cmaes");
  EXPECT_EQ(MakeCmaes(x0, Options(RestartKind::kIpop))->name(), "ipop-cmaes");
  EXPECT_EQ(MakeCmaes(x0, Options(RestartKind::kBipop))->name(), "bipop-cmaes");
  EXPECT_EQ(MakeSepCmaes(x0, Options(RestartKind::kIpop))->name(), "ipop-sep-cmaes");
  EXPECT_EQ(MakeSepCmaes(x0, Options(RestartKind::kBipop))->name(), "bipop-sep-cmaes");
}

}  // namespace
}  // namespace sges
