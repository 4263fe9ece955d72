// Every strategy with box bounds under Minimize: no point the objective sees (candidates, the iterate of the
// loss column, the best and final points) is outside the box, over many seeds, boxes and strategies, and a
// bounded run resumes bit-identically from its saved state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/restarting_cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/bounds_options.h"
#include "sges/core/box.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

const char* const kAlgorithms[] = {"es",    "sges",      "ges",        "asebo",
                                   "cmaes", "sep-cmaes", "ipop-cmaes", "bipop-cmaes"};

// The settings of `sges run` for n (sigma = 0.01 / sqrt(n), lr = 0.5 / n, lambda = 2P), with k = 3 so that
// the subspace methods use their subspace at n = 10; sigma0 sets CMA-ES's initial step size (0: sigma).
std::unique_ptr<Strategy> Make(const std::string& algo, const Eigen::VectorXd& x0, std::uint64_t seed,
                               const BoundsOptions& bounds, double sigma0 = 0.0) {
  const int n = static_cast<int>(x0.size());
  const double sigma = 0.01 / std::sqrt(static_cast<double>(n));
  auto es = [&](auto o) {
    o.es.seed = seed;
    o.es.sigma = sigma;
    o.es.num_directions = 10;
    o.es.noise_table_size = 1 << 16;  // the default's 2^24 entries would take most of the test's time
    o.es.bounds = bounds;
    o.step.learning_rate = 0.5 / n;
    if constexpr (requires { o.sampler.warmup; }) {
      o.sampler.subspace_dim = 3;
      o.sampler.warmup = 3;
    }
    if constexpr (requires { o.sampler.min_components; }) o.sampler.min_components = 2;
    return o;
  };
  if (algo == "es") return MakeVanillaEs(x0, es(VanillaEsOptions{}));
  if (algo == "sges") return MakeSges(x0, es(SgesOptions{}));
  if (algo == "ges") return MakeGuidedEs(x0, es(GuidedEsOptions{}));
  if (algo == "asebo") return MakeAsebo(x0, es(AseboOptions{}));
  CmaesOptions o;
  o.seed = seed;
  o.population = 20;
  o.sigma0 = sigma0 > 0 ? sigma0 : sigma;
  o.bounds = bounds;
  if (algo == "cmaes") return std::make_unique<Cmaes>(x0, o);
  if (algo == "sep-cmaes") return std::make_unique<SepCmaes>(x0, o);
  // Restarts from x0 + U[-2, 2]^n, outside the box in some coordinates, each restarted run under the bounds.
  o.restart.restarts = algo == "ipop-cmaes" ? RestartKind::kIpop : RestartKind::kBipop;
  o.restart.spread = 2.0;
  return MakeCmaes(x0, o);
}

// sum (x - c)^2, counting every point it is given and every one outside box (a NaN included).
class Recording final : public Objective {
 public:
  Recording(Eigen::VectorXd center, const BoundsOptions& bounds)
      : center_(std::move(center)), box_(bounds, static_cast<int>(center_.size()), BoxRepair::kProjection) {}
  int dimension() const override { return static_cast<int>(center_.size()); }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    ++seen_;
    if (box_.FirstOutside(x) >= 0 || x.hasNaN()) {
      if (outside_++ == 0) first_outside_ = x;
    }
    return (x - center_).squaredNorm();
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kNone; }  // counts: one thread only
  std::int64_t seen() const { return seen_; }
  std::int64_t outside() const { return outside_; }
  const Eigen::VectorXd& first_outside() const { return first_outside_; }
  const Box& box() const { return box_; }

 private:
  Eigen::VectorXd center_;
  Box box_;
  mutable std::int64_t seen_ = 0, outside_ = 0;
  mutable Eigen::VectorXd first_outside_;
};

// A box with the objective's optimum c (a point of the box or not) and the bounds.
struct Case {
  std::string name;
  BoundsOptions bounds;
  Eigen::VectorXd center;
};

std::vector<Case> Cases(int n) {
  std::vector<Case> cases;
  // The optimum far outside [-1, 1]^n: the solution is the corner (1, ..., 1), where half of every antithetic
  // pair falls outside.
  cases.push_back({"corner", BoundsOptions::Uniform(-1, 1), Eigen::VectorXd::Constant(n, 3.0)});
  // One box per coordinate, the optimum inside for even coordinates and outside for odd ones.
  Eigen::VectorXd lo(n), hi(n), c(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = -1.0 - 0.1 * i;
    hi[i] = 0.5 + 0.2 * i;
    c[i] = i % 2 == 0 ? 0.25 : hi[i] + 1.0 + i;
  }
  cases.push_back({"per-coordinate", BoundsOptions::PerCoordinate(lo, hi), c});
  // A lower bound only, above the optimum 0: the solution is (0.25, ..., 0.25).
  BoundsOptions lower_only;
  lower_only.lower = Eigen::VectorXd::Constant(1, 0.25);
  cases.push_back({"lower only", lower_only, Eigen::VectorXd::Zero(n)});
  return cases;
}

TEST(Bounds, NoPointTheObjectiveSeesIsOutsideTheBoxForAnyStrategySeedOrBox) {
  const int n = 10;
  for (const Case& c : Cases(n)) {
    for (const char* algo : kAlgorithms) {
      // CMA-ES at sigma's 0.003 and at 0.5, where the transformation folds samples far outside back in.
      for (double sigma0 : {0.0, 0.5}) {
        if (sigma0 > 0 && std::string(algo).find("cmaes") == std::string::npos) continue;
        for (std::uint64_t seed = 1; seed <= 8; ++seed) {
          SCOPED_TRACE(c.name + " " + algo + " sigma0 " + std::to_string(sigma0) + " seed " +
                       std::to_string(seed));
          const Recording f(c.center, c.bounds);
          // x0 ~ N(0, I): outside the box in some coordinates, and started from its projection.
          auto strategy = Make(algo, InitialPoint(seed, n), seed, c.bounds, sigma0);
          SerialEvaluator ev;
          RunOptions run;
          // A restarting CMA-ES converges and restarts within 3e4 evaluations here (checked below).
          const bool restarts = std::string(algo).find("ipop") != std::string::npos;
          run.max_evaluations = restarts ? 30000 : 3000;
          const RunResult r = Minimize(*strategy, f, ev, run);
          ASSERT_EQ(r.termination, Termination::kBudgetExhausted) << r.message;
          EXPECT_EQ(f.outside(), 0) << "first outside: " << f.first_outside().transpose();
          // Every candidate and the iterate of every history row (the loss column) passed through f.
          EXPECT_EQ(f.seen(), r.evaluations + static_cast<std::int64_t>(r.history.size()));
          EXPECT_EQ(f.box().FirstOutside(r.final_x), -1);
          EXPECT_EQ(f.box().FirstOutside(r.best_x), -1);
          EXPECT_EQ(f.box().FirstOutside(strategy->current()), -1);
          if (const auto* restarting = dynamic_cast<const RestartingCmaes*>(strategy.get())) {
            EXPECT_GT(restarting->runs().size(), 1u);  // the restarted runs were bounded too
          }
        }
      }
    }
  }
}

TEST(Bounds, ABoundedRunResumesBitIdenticallyFromItsSavedState) {
  const int n = 10;
  const Case c = Cases(n)[1];
  for (const char* algo : kAlgorithms) {
    SCOPED_TRACE(algo);
    const Recording f(c.center, c.bounds);
    const Eigen::VectorXd x0 = InitialPoint(5, n);
    SerialEvaluator ev;
    RunOptions whole;
    whole.max_evaluations = 1'000'000;
    whole.max_iterations = 40;
    auto straight = Make(algo, x0, 5, c.bounds, 0.3);
    const RunResult expected = Minimize(*straight, f, ev, whole);
    ASSERT_EQ(expected.iterations, 40);

    RunOptions first = whole;
    first.max_iterations = 15;
    auto before = Make(algo, x0, 5, c.bounds, 0.3);
    const RunResult part = Minimize(*before, f, ev, first);
    nlohmann::json state;
    before->SaveState(&state);
    auto after = Make(algo, x0, 5, c.bounds, 0.3);  // as a resume builds it, from the run's options
    after->LoadState(nlohmann::json::parse(state.dump()));
    EXPECT_EQ(after->current(), before->current());  // the iterate of the loss column, as saved
    const RunResult resumed = Minimize(*after, f, ev, whole, &part);

    ASSERT_EQ(resumed.history.size(), expected.history.size());
    for (std::size_t i = 0; i < expected.history.size(); ++i) {
      EXPECT_TRUE(resumed.history[i].SameAs(expected.history[i])) << "row " << i;
    }
    EXPECT_EQ(resumed.final_x, expected.final_x);
    EXPECT_EQ(resumed.best_x, expected.best_x);
    EXPECT_EQ(resumed.best_value, expected.best_value);
  }
}

TEST(Bounds, TheDefaultOptionsHaveNoBoxAndABoundedBatchHasTheStrategysBox) {
  const Eigen::VectorXd x0 = InitialPoint(2, 6);
  for (const char* algo : kAlgorithms) {
    SCOPED_TRACE(algo);
    EXPECT_EQ(Make(algo, x0, 2, BoundsOptions{})->Ask().box, nullptr);
    const CandidateBatch& batch = Make(algo, x0, 2, BoundsOptions::Uniform(-0.5, 0.5))->Ask();
    ASSERT_NE(batch.box, nullptr);
    EXPECT_EQ(batch.box->lower(), Eigen::VectorXd::Constant(6, -0.5));
  }
}

TEST(Bounds, RefusalsNameTheFieldAndTheValue) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  BoundsOptions two_entries;
  two_entries.lower = Eigen::VectorXd::Zero(2);
  struct Refused {
    BoundsOptions bounds;
    std::string message_end;
  };
  const std::vector<Refused> refused = {
      {BoundsOptions::Uniform(1, 1), "bounds.lower = 1 must be < upper = 1"},
      {BoundsOptions::Uniform(std::nan(""), 1), "bounds.lower = nan must be a finite number"},
      {two_entries, "bounds.lower = 0,0 must have 1 entry or n = 6, not 2"}};
  for (const char* algo : kAlgorithms) {
    for (const Refused& r : refused) {
      SCOPED_TRACE(std::string(algo) + ": " + r.message_end);
      try {
        Make(algo, x0, 1, r.bounds);
        ADD_FAILURE() << "accepted";
      } catch (const OptionError& e) {
        EXPECT_EQ(e.key(), "lower");
        const std::string what = e.what();
        ASSERT_GE(what.size(), r.message_end.size());
        EXPECT_EQ(what.substr(what.size() - r.message_end.size()), r.message_end);
      }
    }
  }
}

TEST(Bounds, CmaesStartsAtThePhenotypeX0AndTheEsFamilyAtItsProjection) {
  const BoundsOptions b = BoundsOptions::Uniform(-1, 1);
  Eigen::VectorXd x0(6);
  x0 << 0.2, -0.97, 4.0, 0, 0, 0;  // in the linear part, in the quadratic piece at -1, outside
  for (const char* algo : kAlgorithms) {
    SCOPED_TRACE(algo);
    auto s = Make(algo, x0, 1, b);
    EXPECT_EQ(s->current()[0], 0.2);
    EXPECT_NEAR(s->current()[1], -0.97, 1e-15);
    EXPECT_EQ(s->current()[2], 1.0);
  }
  const Cmaes cma(x0, [&] {
    CmaesOptions o;
    o.bounds = b;
    return o;
  }());
  // The genotype of -0.97: -1.1 + 2 sqrt(0.1 * 0.03); of 1: 1.1.
  EXPECT_NEAR(cma.mean()[1], -1.1 + 2 * std::sqrt(0.1 * 0.03), 1e-15);
  EXPECT_DOUBLE_EQ(cma.mean()[2], 1.1);
}

TEST(Bounds, LoadStateRefusesAnEsIterateOutsideTheBox) {
  const BoundsOptions b = BoundsOptions::Uniform(-1, 1);
  auto s = Make("sges", Eigen::VectorXd::Zero(6), 1, b);
  nlohmann::json state;
  s->SaveState(&state);
  state["x"][2] = 1.5;
  try {
    s->LoadState(state);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("saved x[2] = 1.5 is outside the bounds [-1, 1]"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s->current(), Eigen::VectorXd::Zero(6));  // left as it was
}

}  // namespace
}  // namespace sges
