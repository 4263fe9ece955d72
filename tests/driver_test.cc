#include "sges/driver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "edited_state.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/format.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"
#include "throws.h"

namespace sges {
namespace {

// The paper's black-box settings in dimension n: sigma = 0.01 / sqrt(n), eta = 0.5 / n, k = Tw.
SgesOptions PaperSges(std::uint64_t seed, int n = 1000, int k = 20) {
  SgesOptions o;
  o.es.seed = seed;
  o.es.sigma = 0.01 / std::sqrt(double(n));
  o.step.learning_rate = 0.5 / n;
  o.sampler.subspace_dim = k;
  o.sampler.warmup = k;
  return o;
}

TEST(Minimize, HistoryIsIdenticalForOneTwoAndThreeThreads) {
  const int n = 100;
  const Rastrigin f(n);
  const SgesOptions o = PaperSges(7, n, 5);
  RunOptions run;
  run.max_evaluations = 40 * 100;
  std::vector<RunResult> results;
  for (int threads : {1, 2, 3}) results.push_back(Minimize(f, InitialPoint(7, n), o, run, threads));
  for (size_t r = 1; r < results.size(); ++r) {
    ASSERT_EQ(results[r].history.size(), results[0].history.size());
    for (size_t i = 0; i < results[0].history.size(); ++i) {
      ASSERT_TRUE(results[r].history[i].SameAs(results[0].history[i])) << "row " << i;
    }
    EXPECT_EQ(results[r].final_x, results[0].final_x);
  }
}

TEST(Minimize, SgesBeatsVanillaEsWithThePaperDefaultsOnSphere) {
  // The paper's black-box setting (n = 1000, P = 50, k = 20, 1e5 evaluations). Measured on seeds
  // 2016-2020: SGES ends at 0.036-0.054 and Vanilla ES at 129-141 (the authors' Python: 0.043 and 138.8
  // on seed 2016). Thresholds: SGES below 0.1 (about 2x the worst measured), Vanilla ES in [100, 180].
  const int n = 1000;
  const Sphere f(n);
  for (std::uint64_t seed = 2016; seed <= 2020; ++seed) {
    const Eigen::VectorXd x0 = InitialPoint(seed, n);
    const RunResult sges = Minimize(f, x0, PaperSges(seed), RunOptions{}, 2);
    VanillaEsOptions es;
    es.es = PaperSges(seed).es;
    es.step = PaperSges(seed).step;
    const RunResult vanilla = Minimize(f, x0, es, RunOptions{}, 2);
    EXPECT_EQ(sges.evaluations, 100000);
    EXPECT_EQ(sges.termination, Termination::kBudgetExhausted);
    EXPECT_LT(sges.final_loss, 0.1) << "seed " << seed;
    EXPECT_GT(vanilla.final_loss, 100.0) << "seed " << seed;
    EXPECT_LT(vanilla.final_loss, 180.0) << "seed " << seed;
    EXPECT_LT(sges.final_loss, vanilla.final_loss / 1000) << "seed " << seed;
  }
}

TEST(Minimize, HistoryHasTheDocumentedColumns) {
  const int n = 50;
  const Sphere f(n);
  const SgesOptions o = PaperSges(1, n, 3);
  RunOptions run;
  run.max_evaluations = 2000;
  run.variance_repeats = 3;
  run.variance_every = 2;
  const RunResult r = Minimize(f, InitialPoint(1, n), o, run);
  ASSERT_EQ(r.history.size(), 21u);
  EXPECT_EQ(r.history[0].evaluations, 0);
  EXPECT_DOUBLE_EQ(r.history[0].loss, f.Evaluate(InitialPoint(1, n), {}));
  for (size_t i = 1; i < r.history.size(); ++i) {
    const IterationRecord& row = r.history[i];
    EXPECT_EQ(row.evaluations, 100 * static_cast<std::int64_t>(i));
    EXPECT_TRUE(std::isfinite(row.cosine));
    EXPECT_GE(row.cosine, -1.0);
    EXPECT_LE(row.cosine, 1.0);
    EXPECT_EQ(std::isfinite(row.variance), (i - 1) % 2 == 0) << i;  // probed every 2nd iteration
    // Row i is iteration i - 1: the 3 warm-up iterations draw no subspace direction, every later one some
    // (P = 50 directions, each from the subspace with probability alpha >= alpha_min = 0.3: none in an
    // iteration has probability at most 0.7^50 = 2e-8).
    if (i <= 3) {
      EXPECT_EQ(row.subspace_fraction, 0.0) << i;
    } else {
      EXPECT_GT(row.subspace_fraction, 0.0) << i;
      EXPECT_LE(row.subspace_fraction, 1.0) << i;
    }
    EXPECT_GE(row.seconds, r.history[i - 1].seconds);
  }
  // The probe does not change the run: same history without it.
  run.variance_repeats = 0;
  const RunResult plain = Minimize(f, InitialPoint(1, n), o, run);
  for (size_t i = 0; i < r.history.size(); ++i) EXPECT_EQ(plain.history[i].loss, r.history[i].loss);
}

// The cosine column stays a number when the norms leave double's range: on f = s |x|^2 the estimate and the
// gradient both scale with s, so the first iteration's cosine at s = 1e300 (squared norms overflow to inf)
// and at s = 1e-300 (they underflow to 0) is that of s = 1, to rounding (1e-12: the values' differences
// round differently at each scale, in the 16th digit).
TEST(Minimize, CosineStaysANumberWhenTheGradientsNormLeavesDoublesRange) {
  const int n = 10;
  auto first_cosine = [](double scale) {
    const FunctionObjective f(
        n, [scale](const Eigen::Ref<const Eigen::VectorXd>& x) { return scale * x.squaredNorm(); },
        [scale](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) {
          g = 2.0 * scale * x;
        });
    VanillaEsOptions o;
    o.es.num_directions = 8;
    RunOptions run;
    run.max_iterations = 1;
    return Minimize(f, InitialPoint(3, n), o, run).history.at(1).cosine;
  };
  const double plain = first_cosine(1.0);
  ASSERT_TRUE(std::isfinite(plain));
  EXPECT_NEAR(first_cosine(1e300), plain, 1e-12);
  EXPECT_NEAR(first_cosine(1e-300), plain, 1e-12);
}

TEST(Minimize, NonFiniteValueStopsNamingIterationAndEvaluation) {
  const int n = 10;
  std::atomic<int> calls{0};
  FunctionObjective f(n, [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    // The 2 monitor evaluations (start, after iteration 0) come before candidate 5 of iteration 1.
    return ++calls == 20 + 2 + 6 ? std::nan("") : x.squaredNorm();
  });
  VanillaEsOptions o;
  o.es.num_directions = 10;
  o.es.sigma = 0.01;
  const RunResult r = Minimize(f, Eigen::VectorXd::Ones(n), o, RunOptions{}, 1);
  EXPECT_EQ(r.termination, Termination::kNonFiniteValue);
  EXPECT_TRUE(IsFailure(r.termination));
  EXPECT_NE(r.message.find("iteration 1, evaluation 26"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, 1);
}

TEST(Minimize, SkipPolicyLeavesTheBadPairOut) {
  const int n = 10;
  FunctionObjective f(n, [](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return x[0] > 1.0005 ? std::numeric_limits<double>::infinity() : x.squaredNorm();
  });
  VanillaEsOptions o;
  o.es.num_directions = 10;
  o.es.sigma = 0.01;
  RunOptions run;
  run.max_evaluations = 400;
  run.non_finite = NonFinitePolicy::kSkip;
  const RunResult r = Minimize(f, Eigen::VectorXd::Ones(n), o, run, 1);
  EXPECT_EQ(r.termination, Termination::kBudgetExhausted);
  EXPECT_TRUE(r.final_x.allFinite());
  EXPECT_LT(r.final_loss, r.history[0].loss);
}

TEST(Minimize, ObjectiveExceptionCarriesIterationAndHistory) {
  const int n = 10;
  std::atomic<int> calls{0};
  FunctionObjective f(n, [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (++calls > 50) throw std::runtime_error("simulator crashed");
    return x.squaredNorm();
  });
  VanillaEsOptions o;
  o.es.num_directions = 5;
  try {
    Minimize(f, Eigen::VectorXd::Ones(n), o, RunOptions{}, 2);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_EQ(e.iteration(), 4);  // 1 + 4 x (10 + 1) = 45 calls before iteration 4
    EXPECT_NE(std::string(e.what()).find("simulator crashed"), std::string::npos);
    EXPECT_EQ(e.result().history.size(), 5u);  // the start and 4 iterations are kept
  }
}

// A run continues only the result of the run its strategy's state came from: one that ends at another
// iteration, or whose best point has another size, is refused before anything is evaluated.
TEST(Minimize, RefusesAPreviousResultThatDoesNotFitTheStrategy) {
  const Sphere f(10);
  VanillaEsOptions o;
  RunOptions run;
  run.max_iterations = 3;
  auto strategy = MakeVanillaEs(Eigen::VectorXd::Ones(10), o);
  SerialEvaluator ev;
  const RunResult done = Minimize(*strategy, f, ev, run);
  run.max_iterations = 5;
  RunResult other = done;
  other.iterations = 2;
  sges_test::ExpectRefused([&] { Minimize(*strategy, f, ev, run, &other); },
                           "the result ends at iteration 2, the strategy's state at iteration 3");
  other = done;
  other.best_x = Eigen::VectorXd::Zero(4);
  sges_test::ExpectRefused([&] { Minimize(*strategy, f, ev, run, &other); },
                           "the result's best_x has 4 entries, the strategy's dimension is 10");
  EXPECT_EQ(strategy->iteration(), 3);  // nothing ran
  EXPECT_EQ(Minimize(*strategy, f, ev, run, &done).history.size(), 6u);
}

TEST(Minimize, WrongSizedStartOrBadRunOptionsThrow) {
  const Sphere f(10);
  EXPECT_THROW(Minimize(f, Eigen::VectorXd::Zero(9), SgesOptions{}), std::invalid_argument);
  RunOptions run;
  run.max_evaluations = 0;
  sges_test::ExpectRefused([&] { Minimize(f, Eigen::VectorXd::Zero(10), VanillaEsOptions{}, run); },
                           "RunOptions: max_evaluations = 0 must be >= 1");
  run = {};
  run.variance_repeats = 1;
  sges_test::ExpectRefused([&] { Minimize(f, Eigen::VectorXd::Zero(10), VanillaEsOptions{}, run); },
                           "RunOptions: variance_repeats = 1 must be 0 (off) or >= 2");
}

// A policy cast in from an integer would behave as kSkip without saying so.
TEST(Minimize, NonFinitePolicyOutsideTheEnumIsRefusedNamingTheValue) {
  const Sphere f(10);
  RunOptions run;
  run.non_finite = static_cast<NonFinitePolicy>(4);
  std::string why;
  EXPECT_FALSE(run.IsValid(&why));
  EXPECT_EQ(why, "non_finite = 4 is not a NonFinitePolicy (stop or skip)");
  sges_test::ExpectRefused([&] { Minimize(f, Eigen::VectorXd::Zero(10), VanillaEsOptions{}, run); },
                           "RunOptions: non_finite = 4 is not a NonFinitePolicy (stop or skip)");
  run.non_finite = NonFinitePolicy::kSkip;
  EXPECT_TRUE(run.IsValid(&why));
}

TEST(Minimize, StopsAtTargetIterationsAndUserRequest) {
  const Sphere f(10);
  VanillaEsOptions o;
  o.es.sigma = 0.01;
  o.step.learning_rate = 0.05;
  RunOptions run;
  run.target_value = 5.0;
  EXPECT_EQ(Minimize(f, Eigen::VectorXd::Ones(10), o, run).termination, Termination::kTargetReached);
  run = {};
  run.max_iterations = 3;
  const RunResult r = Minimize(f, Eigen::VectorXd::Ones(10), o, run);
  EXPECT_EQ(r.termination, Termination::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
  run = {};
  run.on_iteration = [](const IterationRecord& row, const Strategy&) { return row.iteration < 2; };
  EXPECT_EQ(Minimize(f, Eigen::VectorXd::Ones(10), o, run).termination, Termination::kUserStopped);
}

// A loss of -inf at the iterate is a non-finite value, not the default target of -inf reached.
TEST(Minimize, MinusInfinityAtTheIterateIsNoTargetReached) {
  // On one thread the loop evaluates the iterate (row 0), iteration 1's 8 candidates, then the iterate
  // after iteration 1: the 10th evaluation of each run.
  int count = 0;
  FunctionObjective f(4, [&count](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return ++count == 10 ? -std::numeric_limits<double>::infinity() : x.squaredNorm();
  });
  VanillaEsOptions o;
  o.es.num_directions = 4;
  o.es.sigma = 0.01;
  o.step.learning_rate = 0.05;
  RunOptions run;
  run.max_evaluations = 200;
  const RunResult r = Minimize(f, Eigen::VectorXd::Ones(4), o, run);
  EXPECT_EQ(r.termination, Termination::kNonFiniteValue);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_NE(r.message.find("returned -inf at the iterate after iteration 1"), std::string::npos) << r.message;
  run.non_finite = NonFinitePolicy::kSkip;
  count = 0;
  EXPECT_EQ(Minimize(f, Eigen::VectorXd::Ones(4), o, run).termination, Termination::kBudgetExhausted);
}

TEST(Minimize, NonFiniteLossAtTheStartStopsBeforeAnyEvaluation) {
  FunctionObjective f(4, [](const Eigen::Ref<const Eigen::VectorXd>&) { return std::nan(""); });
  const RunResult r = Minimize(f, Eigen::VectorXd::Ones(4), VanillaEsOptions{});
  EXPECT_EQ(r.termination, Termination::kNonFiniteValue);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.history.size(), 1u);
  EXPECT_NE(r.message.find("at the iterate after iteration 0"), std::string::npos) << r.message;
}

// Finite values whose differences overflow (1e308 - -1e308) give an infinite estimate: every gradient
// strategy stops with kNonFiniteValue and keeps its iterate, instead of a NaN iterate (SGES, Guided ES)
// or an internal error (ASEBO's covariance).
TEST(Minimize, OverflowingEstimateStopsWithTheIterateKept) {
  const int n = 6;
  FunctionObjective f(n,
                      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x[1] > 1.0 ? 1e308 : -1e308; });
  RunOptions run;
  run.max_evaluations = 200;
  VanillaEsOptions es;
  SgesOptions sges;
  GuidedEsOptions ges;
  AseboOptions asebo;
  sges.sampler.subspace_dim = ges.sampler.subspace_dim = asebo.sampler.subspace_dim = 2;
  sges.sampler.warmup = ges.sampler.warmup = asebo.sampler.warmup = 2;
  for (GradientEsOptions* e : {&es.es, &sges.es, &ges.es, &asebo.es}) {
    e->num_directions = 4;
    e->sigma = 0.1;
  }
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(n);
  const RunResult results[] = {Minimize(f, x0, es, run), Minimize(f, x0, sges, run),
                               Minimize(f, x0, ges, run), Minimize(f, x0, asebo, run)};
  for (const RunResult& r : results) {
    EXPECT_EQ(r.termination, Termination::kNonFiniteValue) << r.message;
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(r.final_x, x0);
    EXPECT_NE(r.message.find("estimate of iteration 0 is not finite"), std::string::npos) << r.message;
  }
}

TEST(Minimize, EveryObjectiveExceptionBecomesARunError) {
  struct Throwing final : Objective {
    int dimension() const override { return 3; }
    double Evaluate(const Eigen::Ref<const Eigen::VectorXd>&, const EvalKey& key) const override {
      if (key.candidate == UINT32_MAX) throw 42;  // the iterate, not a candidate
      return 1.0;
    }
    bool has_gradient() const override { return true; }
    void Gradient(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) const override {
      throw std::runtime_error("no gradient today");
    }
  } f;
  RunOptions run;
  try {
    Minimize(f, Eigen::VectorXd::Ones(3), VanillaEsOptions{}, run);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown exception"), std::string::npos) << e.what();
  }
  run.record_loss = false;
  try {
    Minimize(f, Eigen::VectorXd::Ones(3), VanillaEsOptions{}, run);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("gradient threw at iteration 0 (no gradient today)"),
              std::string::npos)
        << e.what();
  }
}

// Each Minimize clones a non-thread-safe objective anew: a new objective at the address of the last
// run's is not evaluated through the old one's clones.
TEST(Minimize, ANewObjectiveAtTheSameAddressIsClonedAnew) {
  struct Shifted final : Objective {
    double offset = 0.0;
    int dimension() const override { return 4; }
    double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
      return (x.array() - offset).square().sum();
    }
    ThreadSafety thread_safety() const override { return ThreadSafety::kNone; }
    std::unique_ptr<Objective> Clone() const override { return std::make_unique<Shifted>(*this); }
  };
  VanillaEsOptions o;
  o.es.num_directions = 4;
  o.es.sigma = 0.1;
  o.step.learning_rate = 0.05;
  RunOptions run;
  run.max_evaluations = 400;
  ThreadPoolEvaluator pool(2, Scheduling::kParallel);
  SerialEvaluator serial;
  Shifted f;
  for (double offset : {1.0, -1.0}) {
    f.offset = offset;
    auto a = MakeVanillaEs(Eigen::VectorXd::Zero(4), o), b = MakeVanillaEs(Eigen::VectorXd::Zero(4), o);
    EXPECT_EQ(Minimize(*a, f, pool, run).final_x, Minimize(*b, f, serial, run).final_x) << offset;
  }
}

// on_row sees every row as it joins the history, row 0 included, in order; a continued run reports only
// its new rows. A result written without its history reads back with the history given apart.
TEST(Minimize, OnRowSeesEachRowOnceAndTheResultReadsBackWithItsHistoryApart) {
  const Sphere f(10);
  VanillaEsOptions o;
  o.es.num_directions = 5;
  o.es.sigma = 0.01;
  o.es.noise_table_size = NoiseTable::kBlockSize;
  o.step.learning_rate = 0.05;
  RunOptions run;
  run.max_iterations = 4;
  std::vector<IterationRecord> seen;
  run.on_row = [&](const IterationRecord& row) { seen.push_back(row); };
  auto strategy = MakeVanillaEs(Eigen::VectorXd::Ones(10), o);
  SerialEvaluator serial;
  const RunResult first = Minimize(*strategy, f, serial, run);
  ASSERT_EQ(seen.size(), 5u);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_TRUE(seen[i].SameAs(first.history[i])) << i;
  const nlohmann::json doc = ToJsonWithoutHistory(first);
  EXPECT_FALSE(doc.contains("history"));
  const RunResult back = RunResultFromJson(nlohmann::json::parse(doc.dump()), first.history);
  EXPECT_EQ(back.iterations, first.iterations);
  EXPECT_EQ(back.best_x, first.best_x);
  ASSERT_EQ(back.history.size(), first.history.size());
  // The history must fit the counters, as in RunResultFromJson(doc).
  EXPECT_THROW(RunResultFromJson(doc, {first.history.begin(), first.history.end() - 1}),
               std::invalid_argument);
  seen.clear();
  run.max_iterations = 6;
  const RunResult second = Minimize(*strategy, f, serial, run, &back);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].iteration, 5);
  EXPECT_TRUE(seen[1].SameAs(second.history.back()));
}

// JSON text writes best_value's +inf (no finite value seen yet) as null; it must read back as +inf, or a
// resumed run would never record a best.
TEST(RunResultJson, BestValueOfInfinitySurvivesJsonText) {
  RunResult r;
  r.history.emplace_back();
  const RunResult back = RunResultFromJson(nlohmann::json::parse(ToJson(r).dump()));
  EXPECT_EQ(back.best_value, std::numeric_limits<double>::infinity());
  r.best_value = 2.5;
  r.best_x = r.final_x = Eigen::VectorXd::Ones(2);
  EXPECT_EQ(RunResultFromJson(nlohmann::json::parse(ToJson(r).dump())).best_value, 2.5);
}

// A result edited by hand to hold a count, a time or a point no run produces is refused naming the field;
// a run that ended before its first iteration (iterations 0, a single history row) reads back.
TEST(RunResultJson, RefusesValuesNoRunProduces) {
  using testing::Edited;
  const Sphere f(10);
  RunOptions run;
  run.max_iterations = 3;
  const nlohmann::json saved = ToJson(Minimize(f, Eigen::VectorXd::Ones(10), VanillaEsOptions{}, run));
  auto message = [](const nlohmann::json& doc) {
    try {
      RunResultFromJson(doc);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(saved), "");
  EXPECT_EQ(message(Edited(saved, "/evaluations", -5)), "run result: evaluations = -5 must be >= 0");
  EXPECT_EQ(message(Edited(saved, "/iterations", -1)), "run result: iterations = -1 must be >= 0");
  EXPECT_EQ(message(Edited(saved, "/seconds", -2.5)),
            "run result: seconds = -2.5 must be a finite number >= 0");
  EXPECT_EQ(message(Edited(saved, "/seconds", std::numeric_limits<double>::infinity())),
            "run result: seconds = inf must be a finite number >= 0");
  EXPECT_EQ(message(Edited(saved, "/best_x", std::vector<double>(3, 0.0))),
            "run result: best_x has 3 entries, final_x 10");
  EXPECT_EQ(message(Edited(saved, "/history/2/1", -300)),
            "run result: history row 2 has iteration = 2 and evaluations = -300; both must be >= 0");
  EXPECT_EQ(message(Edited(saved, "/history/1/0", -1)),
            "run result: history row 1 has iteration = -1 and evaluations = 100; both must be >= 0");
  // Rows follow one another (one iteration each, evaluations never fewer), and the counters end where the
  // last row does (the evaluations may be more: a batch that held a non-finite value ends a run unrecorded).
  EXPECT_EQ(message(Edited(saved, "/history/2/0", 1)),
            "run result: history row 2 (iteration 1, evaluations 200) does not follow row 1 (iteration 1, "
            "evaluations 100)");
  EXPECT_EQ(message(Edited(saved, "/history/3/1", 150)),
            "run result: history row 3 (iteration 3, evaluations 150) does not follow row 2 (iteration 2, "
            "evaluations 200)");
  EXPECT_EQ(message(Edited(saved, "/iterations", 4)),
            "run result: iterations = 4 differs from the last history row's 3");
  EXPECT_EQ(message(Edited(saved, "/evaluations", 299)),
            "run result: evaluations = 299 is below the last history row's 300");
  EXPECT_EQ(message(Edited(saved, "/evaluations", 400)), "");
  // The best is a finite value with its point, or +inf (null) with none.
  auto best = [](const std::string& value, int entries) {
    return "run result: best_value = " + value + " with " + std::to_string(entries) +
           " entries of best_x: a run has a finite best with its point, or +inf (null) and none";
  };
  EXPECT_EQ(message(Edited(saved, "/best_value", std::numeric_limits<double>::quiet_NaN())), best("nan", 10));
  EXPECT_EQ(message(Edited(saved, "/best_value", -std::numeric_limits<double>::infinity())),
            best("-inf", 10));
  EXPECT_EQ(message(Edited(saved, "/best_value", nullptr)), best("inf", 10));
  EXPECT_EQ(message(Edited(saved, "/best_x", std::vector<double>{})),
            best(Str(saved.at("best_value").get<double>()), 0));
  run.max_evaluations = 10;  // less than one batch
  const RunResult none = Minimize(f, Eigen::VectorXd::Ones(10), VanillaEsOptions{}, run);
  ASSERT_EQ(none.iterations, 0);
  EXPECT_EQ(RunResultFromJson(ToJson(none)).history.size(), 1u);
}

// A termination cast in from an integer is named as invalid (it was "unknown"), and matches none of the
// names that the CLI compares a saved result's termination with.
// Vanilla ES that reports a stop once it has done stop_at iterations.
class StopsAfter final : public Strategy {
 public:
  StopsAfter(const VanillaEsOptions& o, int n, std::int64_t stop_at)
      : inner_(MakeVanillaEs(Eigen::VectorXd::Ones(n), o)), stop_at_(stop_at) {}
  std::string name() const override { return inner_->name(); }
  int dimension() const override { return inner_->dimension(); }
  const CandidateBatch& Ask() override { return inner_->Ask(); }
  void Tell(std::span<const double> values) override { inner_->Tell(values); }
  const Eigen::VectorXd& current() const override { return inner_->current(); }
  std::int64_t iteration() const override { return inner_->iteration(); }
  StrategyInfo info() const override { return inner_->info(); }
  void SaveState(nlohmann::json* state) const override { inner_->SaveState(state); }
  void LoadState(const nlohmann::json& state) override { inner_->LoadState(state); }
  std::string StopReason() const override {
    return iteration() >= stop_at_ ? "test: stop after " + std::to_string(stop_at_) : "";
  }

 private:
  std::unique_ptr<Strategy> inner_;
  std::int64_t stop_at_;
};

TEST(Minimize, StrategyStopEndsTheRunBeforeTheLimitsAndIsNoFailure) {
  const Sphere f(10);
  VanillaEsOptions o;
  o.es.num_directions = 4;
  o.es.sigma = 0.01;
  o.step.learning_rate = 0.05;
  o.es.noise_table_size = 1 << 16;
  SerialEvaluator ev;
  RunOptions run;
  run.max_evaluations = 1000;
  StopsAfter a(o, 10, 5);
  const RunResult r = Minimize(a, f, ev, run);
  EXPECT_EQ(r.termination, Termination::kStrategyStopped);
  EXPECT_EQ(r.message, "test: stop after 5");
  EXPECT_EQ(r.iterations, 5);
  EXPECT_EQ(r.evaluations, 5 * 8);
  EXPECT_EQ(r.history.size(), 6u);
  EXPECT_FALSE(IsFailure(r.termination));
  EXPECT_EQ(ToString(r.termination), "strategy_stopped");
  EXPECT_EQ(ToJson(r).at("termination"), "strategy_stopped");
  // Checked before the iteration limit and the budget, which the next iteration would also meet.
  run.max_iterations = 5;
  run.max_evaluations = 5 * 8 + 7;
  StopsAfter b(o, 10, 5);
  EXPECT_EQ(Minimize(b, f, ev, run).termination, Termination::kStrategyStopped);
  // A target reached by the same iteration comes first (it is checked right after it).
  run = {};
  run.target_value = std::numeric_limits<double>::infinity();
  StopsAfter c(o, 10, 1);
  EXPECT_EQ(Minimize(c, f, ev, run).termination, Termination::kTargetReached);
  // A strategy stopped from the start (a state loaded after the stop) runs no batch.
  run = {};
  StopsAfter d(o, 10, 0);
  const RunResult none = Minimize(d, f, ev, run);
  EXPECT_EQ(none.termination, Termination::kStrategyStopped);
  EXPECT_EQ(none.evaluations, 0);
}

// CMA-ES has the convenience form of the ES family, and any strategy a factory builds has the factory form:
// both run as the strategy run by hand on a serial evaluator does, bit for bit.
TEST(Minimize, CmaesAndFactoryBuiltStrategiesHaveTheConvenienceForms) {
  const Sphere f(8);
  CmaesOptions o;
  o.seed = 5;
  o.sigma0 = 0.3;
  RunOptions run;
  run.max_evaluations = 400;
  const Eigen::VectorXd x0 = InitialPoint(5, 8);
  Cmaes by_hand(x0, o);
  SerialEvaluator serial;
  const RunResult expected = Minimize(by_hand, f, serial, run);
  const RunResult short_form = Minimize(f, x0, o, run, /*threads=*/2);
  ASSERT_EQ(short_form.history.size(), expected.history.size());
  for (std::size_t i = 0; i < expected.history.size(); ++i)
    EXPECT_TRUE(short_form.history[i].SameAs(expected.history[i])) << i;
  EXPECT_EQ(short_form.final_x, expected.final_x);
  SepCmaes sep_by_hand(x0, o);
  const RunResult sep_expected = Minimize(sep_by_hand, f, serial, run);
  const RunResult sep = Minimize(f, std::make_unique<SepCmaes>(x0, o), run);
  EXPECT_EQ(sep.final_x, sep_expected.final_x);
  EXPECT_NE(sep.final_x, expected.final_x);
  EXPECT_THROW(Minimize(f, Eigen::VectorXd::Zero(7), o), std::invalid_argument);
  EXPECT_THROW(Minimize(f, std::unique_ptr<Strategy>()), std::invalid_argument);
}

TEST(Termination, ToStringNamesAValueOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<Termination>(10)), "invalid Termination (10)");
  for (Termination t : {Termination::kNotRun, Termination::kBudgetExhausted, Termination::kMaxIterations,
                        Termination::kTargetReached, Termination::kTimeLimit, Termination::kNonFiniteValue,
                        Termination::kUserStopped, Termination::kStrategyStopped, Termination::kStagnation,
                        Termination::kStepTolerance}) {
    EXPECT_NE(ToString(t), ToString(static_cast<Termination>(10)));
    EXPECT_EQ(ToString(t).find("invalid"), std::string::npos) << ToString(t);
  }
  RunResult r;
  r.termination = static_cast<Termination>(10);
  EXPECT_EQ(ToJson(r).at("termination"), "invalid Termination (10)");
}

}  // namespace
}  // namespace sges
