#include "sges/es/gradient_es.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "edited_state.h"
#include "es/es_test_util.h"
#include "refusal.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/direction_sampler.h"
#include "sges/es/factories.h"
#include "sges/es/isotropic_sampler.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

constexpr int kN = 20;

// f(x) = a^T x (+ x^T x / 2 when quadratic): antithetic differences are exactly 2 sigma grad^T eps.
FunctionObjective Linear(const Eigen::VectorXd& a, bool quadratic = false) {
  return FunctionObjective(kN, [a, quadratic](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return a.dot(x) + (quadratic ? 0.5 * x.squaredNorm() : 0.0);
  });
}

std::shared_ptr<const NoiseTable> Table() { return NoiseTable::Shared(21, std::int64_t{1} << 22); }

std::vector<double> Values(const Objective& f, const CandidateBatch& batch) {
  std::vector<double> v(static_cast<size_t>(batch.size()));
  SerialEvaluator ev;
  ev.Evaluate(f, batch, v);
  return v;
}

// R independent probe estimates at the strategy's current state, one per column.
Eigen::MatrixXd Probes(GradientEs& es, const Objective& f, int repeats) {
  Eigen::MatrixXd g(kN, repeats);
  for (int r = 0; r < repeats; ++r) g.col(r) = es.ProbeEstimate(Values(f, es.AskProbe(r)));
  return g;
}

// Checks every coordinate of the column mean of g against expected within 5 standard errors.
void ExpectMean(const Eigen::MatrixXd& g, const Eigen::VectorXd& expected) {
  const Eigen::VectorXd mean = g.rowwise().mean();
  for (int i = 0; i < kN; ++i) {
    const double se = std::sqrt((g.row(i).array() - mean[i]).square().sum() / (g.cols() - 1) / g.cols());
    EXPECT_NEAR(mean[i], expected[i], 5 * se) << "coordinate " << i;
  }
}

SgesOptions SmallSges(Exploration exploration, bool inverse, double alpha) {
  SgesOptions o;
  o.es.seed = 4;
  o.es.num_directions = 5;
  o.es.sigma = 0.1;
  o.es.inverse_covariance = inverse;
  o.sampler.subspace_dim = 4;
  o.sampler.warmup = 4;
  o.sampler.exploration = exploration;
  o.sampler.alpha.alpha0 = alpha;
  o.sampler.alpha.adaptive = false;
  o.step.learning_rate = 1e-3;
  return o;
}

// Runs the warm-up so that the subspace is in use.
void WarmUp(GradientEs& es, const Objective& f, int iterations) {
  for (int t = 0; t < iterations; ++t) es.Tell(Values(f, es.Ask()));
}

// SGES with options o from InitialPoint(seed, kN), after iterations on f.
std::unique_ptr<GradientEs> SgesAfter(std::uint64_t seed, const SgesOptions& o, const Objective& f,
                                      int iterations) {
  auto es = MakeSges(InitialPoint(seed, kN), o, Table());
  WarmUp(*es, f, iterations);
  return es;
}

TEST(GradientEs, VanillaEstimateIsUnbiasedOnALinearFunction) {
  const Eigen::VectorXd a = InitialPoint(1, kN);
  const FunctionObjective f = Linear(a);
  VanillaEsOptions o;
  o.es.seed = 9;
  o.es.num_directions = 10;
  o.es.sigma = 0.05;
  auto es = MakeVanillaEs(Eigen::VectorXd::Zero(kN), o, Table());
  ExpectMean(Probes(*es, f, 3000), a);
}

TEST(GradientEs, SgesEstimateHasMeanSigmaTimesGradient) {
  // Without Sigma^-1 the estimate is unbiased for Sigma grad f, Sigma = alpha n/k U U^T + (1 - alpha) I.
  const Eigen::VectorXd a = InitialPoint(2, kN);
  const FunctionObjective f = Linear(a);
  auto es = MakeSges(Eigen::VectorXd::Zero(kN), SmallSges(Exploration::kFullSpace, false, 0.3), Table());
  WarmUp(*es, f, 4);
  const auto& s = dynamic_cast<const SelfGuidedSampler&>(es->sampler());
  const Eigen::MatrixXd u = s.archive().Basis();
  const Eigen::MatrixXd sigma = 0.3 * kN / 4.0 * u * u.transpose() + 0.7 * Eigen::MatrixXd::Identity(kN, kN);
  ExpectMean(Probes(*es, f, 3000), sigma * a);
}

// The mean and total variance of SGES's estimate with Sigma^-1 at the state after the warm-up, on
// f(x) = a^T x + |x|^2 / 2: the antithetic difference is exactly linear, so the estimate is unbiased for
// grad f(theta), and its total variance is Omega / P (P = 5 directions averaged) for Omega the variance of
// one direction's estimate, given as a function of the basis U and the gradient. The mean check uses 5
// standard errors per coordinate; the variance check uses 5 standard errors of the mean squared error,
// estimated from the 4000 repeats. Returns Omega.
double ExpectUnbiasedWithVarianceOmega(
    Exploration exploration, double alpha,
    const std::function<double(const Eigen::MatrixXd&, const Eigen::VectorXd&)>& omega_of) {
  const Eigen::VectorXd a = InitialPoint(3, kN);
  const FunctionObjective f = Linear(a, /*quadratic=*/true);
  auto es = MakeSges(InitialPoint(8, kN), SmallSges(exploration, true, alpha), Table());
  WarmUp(*es, f, 4);
  const Eigen::VectorXd grad = a + es->current();
  const auto& s = dynamic_cast<const SelfGuidedSampler&>(es->sampler());
  EXPECT_TRUE(s.subspace_active());
  const Eigen::MatrixXd u = s.archive().Basis();
  const double omega = omega_of(u, grad);
  const int repeats = 4000;
  const Eigen::MatrixXd g = Probes(*es, f, repeats);
  ExpectMean(g, grad);
  const Eigen::ArrayXd sq = (g.colwise() - grad).colwise().squaredNorm().transpose().array();
  const double var = sq.mean();
  const double se = std::sqrt((sq - var).square().sum() / (repeats - 1) / repeats);
  EXPECT_NEAR(var, omega / 5.0, 5 * se);
  return omega;
}

// Complement exploration: Omega is the paper's Eq. 6.
TEST(GradientEs, InverseCovarianceEstimateIsUnbiasedAndHasTheVarianceOfEq6) {
  const double alpha = 0.3;
  double vanilla = 0;
  const double omega = ExpectUnbiasedWithVarianceOmega(
      Exploration::kComplement, alpha, [&](const Eigen::MatrixXd& u, const Eigen::VectorXd& grad) {
        const int k = static_cast<int>(u.cols());
        const double in = (u.transpose() * grad).squaredNorm();
        const double out = grad.squaredNorm() - in;
        vanilla = (kN + 1) * grad.squaredNorm();
        return (k + 2) / alpha * in + (kN - k + 2) / (1 - alpha) * out - grad.squaredNorm();
      });
  // And the variance reduction is real here: Vanilla ES's (n + 1)|grad|^2 / P is larger.
  EXPECT_LT(omega, vanilla);
}

// Full-space exploration (the default): a direction is sqrt(n/k) U z (z ~ N(0, I_k)) with probability
// alpha, else e ~ N(0, I_n), so Sigma = alpha (n/k) U U^T + (1 - alpha) I, with eigenvalue
// l1 = alpha n/k + 1 - alpha on span(U) and l2 = 1 - alpha off it. One direction's estimate is
// Sigma^-1 eps eps^T grad, and E|Sigma^-1 eps eps^T grad|^2 = E[(eps^T grad)^2 eps^T Sigma^-2 eps] is, by
// the Gaussian moments E[(z^T h)^2 |z|^2] = (k + 2)|h|^2 and E[(e^T g)^2 e^T M e] = tr(M)|g|^2 + 2 g^T M g,
//   alpha (n/k)^2 (k + 2) |U^T grad|^2 / l1^2
//   + (1 - alpha) [(k / l1^2 + (n - k) / l2^2) |grad|^2 + 2 (|U^T grad|^2 / l1^2 + |grad_out|^2 / l2^2)],
// and Omega is that minus |grad|^2 (for alpha = 0 it is Vanilla ES's (n + 1)|grad|^2).
TEST(GradientEs, InverseCovarianceEstimateIsUnbiasedWithFullSpaceExploration) {
  const double alpha = 0.3;
  ExpectUnbiasedWithVarianceOmega(
      Exploration::kFullSpace, alpha, [&](const Eigen::MatrixXd& u, const Eigen::VectorXd& grad) {
        const double k = static_cast<double>(u.cols()), n = kN;
        const double in = (u.transpose() * grad).squaredNorm();
        const double all = grad.squaredNorm(), out = all - in;
        const double cs = n / k, l1 = alpha * cs + 1 - alpha, l2 = 1 - alpha;
        const double second = alpha * cs * cs * (k + 2) * in / (l1 * l1) +
                              (1 - alpha) * ((k / (l1 * l1) + (n - k) / (l2 * l2)) * all +
                                             2 * (in / (l1 * l1) + out / (l2 * l2)));
        return second - all;
      });
}

TEST(GradientEs, EliteKeepsTheBestPairsAndStdNormalizes) {
  VanillaEsOptions o;
  o.es.seed = 5;
  o.es.num_directions = 4;
  o.es.num_elite = 2;
  o.es.normalize_by_std = true;
  o.es.sigma = 0.5;
  o.step.learning_rate = 1.0;
  auto es = MakeVanillaEs(Eigen::VectorXd::Zero(kN), o, Table());
  es->Ask();
  // min per pair: 1, -3, 0, 2 -> pairs 1 and 2 are kept.
  const std::vector<double> v = {1, 4, -3, 5, 0, 7, 2, 3};
  const DirectionSet dirs = es->directions();
  es->Tell(v);
  const std::vector<double> kept = {-3, 5, 0, 7};
  double mean = 0, var = 0;
  for (double x : kept) mean += x / 4;
  for (double x : kept) var += (x - mean) * (x - mean) / 4;
  const double div = 2 * 0.5 * 2 * std::sqrt(var);
  const Eigen::VectorXd expected =
      ((-3 - 5) * dirs.scale[1] * dirs.Raw(1, kN) + (0 - 7) * dirs.scale[2] * dirs.Raw(2, kN)) / div;
  EXPECT_LT((*es->info().estimate - expected).norm(), 1e-12);
  EXPECT_LT((es->current() + expected).norm(), 1e-12);  // SGD with lr 1 from 0
}

TEST(GradientEs, NonFinitePairsAreLeftOut) {
  VanillaEsOptions o;
  o.es.seed = 5;
  o.es.num_directions = 3;
  o.es.sigma = 1.0;
  auto es = MakeVanillaEs(Eigen::VectorXd::Zero(kN), o, Table());
  es->Ask();
  const DirectionSet dirs = es->directions();
  es->Tell(std::vector<double>{1, 2, NAN, 0, 5, 1});
  const Eigen::VectorXd expected = ((1 - 2) * dirs.Raw(0, kN) + (5 - 1) * dirs.Raw(2, kN)) / (2 * 1.0 * 2);
  EXPECT_LT((*es->info().estimate - expected).norm(), 1e-12);
}

TEST(GradientEs, SaveLoadContinuesBitIdentically) {
  const Sphere f(kN);
  SgesOptions o = SmallSges(Exploration::kFullSpace, false, 0.5);
  o.sampler.alpha.adaptive = true;
  o.step.kind = StepKind::kAdam;
  auto a = SgesAfter(1, o, f, 7);
  const nlohmann::json state = testing::SavedState(*a);
  auto b = MakeSges(InitialPoint(1, kN), o, Table());
  b->LoadState(nlohmann::json::parse(state.dump()));
  WarmUp(*a, f, 5);
  WarmUp(*b, f, 5);
  EXPECT_EQ(a->current(), b->current());
  EXPECT_EQ(a->sampler().alpha(), b->sampler().alpha());
  o.es.seed = 99;
  auto c = MakeSges(InitialPoint(1, kN), o, Table());
  EXPECT_THROW(c->LoadState(state), std::invalid_argument);  // another run's state
}

// A state that does not fit (here an SGD run's state given to an Adam run) leaves the strategy as it was,
// and a malformed one is an invalid_argument too, not a raw json exception.
TEST(GradientEs, LoadStateIsAllOrNothing) {
  const Sphere f(kN);
  SgesOptions o = SmallSges(Exploration::kFullSpace, false, 0.5);
  const nlohmann::json saved = testing::SavedState(*SgesAfter(1, o, f, 7));
  o.step.kind = StepKind::kAdam;
  auto b = MakeSges(InitialPoint(1, kN), o, Table());
  nlohmann::json before = testing::SavedState(*b), after;
  EXPECT_THROW(b->LoadState(saved), std::invalid_argument);
  b->SaveState(&after);
  EXPECT_EQ(after.dump(), before.dump());
  try {
    b->LoadState(nlohmann::json{{"strategy", "sges"}, {"seed", 4}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("malformed state"), std::string::npos) << e.what();
  }
  b->SaveState(&after);
  EXPECT_EQ(after.dump(), before.dump());
}

// A state with a valid shape but a value no run produces (edited by hand) is refused naming the field and
// value, and the strategy stays as it was; the values a run does reach load.
TEST(GradientEs, LoadStateRefusesValuesNoRunProduces) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const Sphere f(kN);
  SgesOptions o = SmallSges(Exploration::kFullSpace, false, 0.5);
  o.sampler.alpha.adaptive = true;
  o.step.kind = StepKind::kAdam;
  const nlohmann::json saved = testing::SavedState(*SgesAfter(1, o, f, 7));
  auto b = SgesAfter(2, o, f, 2);  // differs from the saved state everywhere
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefusedAndKept(*b, Edited(saved, "/iteration", -5), "GradientEs: saved iteration = -5 must be >= 0");
  // Integers are read exactly (JsonInteger): get<int>() took 2.5 as 2 and NaN with undefined behaviour.
  const std::string not_integer =
      "GradientEs: malformed state ([json.exception.type_error.302] type must be an "
      "integer in [";
  ExpectRefusedAndKept(*b, Edited(saved, "/iteration", 6.5), not_integer);
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/archive/size", 2.5), not_integer);
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/archive/next", 4294967297LL), not_integer);
  ExpectRefusedAndKept(*b, Edited(saved, "/seed", nan), not_integer);
  // Found by fuzz/state_fuzz.cc: a counter at 2^63 - 1 loaded, and the next iteration overflowed it.
  const std::string too_many = "type must be a count of at most 2^53 = 9007199254740992, but is ";
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/observed", std::numeric_limits<std::int64_t>::max()),
                       too_many + "9223372036854775807");
  ExpectRefusedAndKept(*b, Edited(saved, "/iteration", kMaxSavedCount + 1), too_many);
  ExpectRefusedAndKept(*b, Edited(saved, "/subspace_fraction", 1.5),
                       "GradientEs: saved subspace_fraction = 1.5 must be in [0, 1]");
  ExpectRefusedAndKept(*b, Edited(saved, "/subspace_fraction", nan), "subspace_fraction = nan");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/alpha", nan),
                       "SelfGuidedSampler: saved alpha = nan must be in (0, 1)");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/alpha", 1.0), "saved alpha = 1 must be in (0, 1)");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/alpha", -0.2), "saved alpha = -0.2 must be in (0, 1)");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/observed", -1),
                       "SelfGuidedSampler: saved observed = -1 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/step/steps", -3), "StepRule: saved steps = -3 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/step/m/2", nan), "StepRule: saved m[2] = nan is not a number");
  ExpectRefusedAndKept(*b, Edited(saved, "/step/v/4", -1e-9), "StepRule: saved v[4] = -1e-09 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/x", std::vector<double>(kN - 1, 0.0)), "state has dimension 19");
  ExpectRefusedAndKept(*b, Edited(saved, "/estimate", std::vector<double>(kN + 1, 0.0)), "expected 20");

  // Reachable: alpha at either clamp bound, iteration 0 with an empty archive, an infinite Adam moment.
  for (double alpha : {o.sampler.alpha.alpha_min, o.sampler.alpha.alpha_max}) {
    b->LoadState(Edited(saved, "/sampler/alpha", alpha));
    EXPECT_EQ(b->sampler().alpha(), alpha);
  }
  b->LoadState(Edited(saved, "/step/v/0", std::numeric_limits<double>::infinity()));
  auto fresh = MakeSges(InitialPoint(1, kN), o, Table());
  b->LoadState(testing::SavedState(*fresh));
  EXPECT_EQ(b->iteration(), 0);
  EXPECT_EQ(b->current(), fresh->current());
}

// Every Tell applies one step and pushes one estimate into the sampler's archive: a state whose step count
// differs from its iteration, or whose archive does not hold what its sampler observed, is refused, the
// strategy left as it was.
TEST(GradientEs, LoadStateRefusesCountsThatDisagree) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const Sphere f(kN);
  SgesOptions o = SmallSges(Exploration::kFullSpace, false, 0.5);
  o.step.kind = StepKind::kMomentum;
  const nlohmann::json saved = testing::SavedState(*SgesAfter(1, o, f, 7));
  auto b = SgesAfter(2, o, f, 2);
  ExpectRefusedAndKept(*b, Edited(saved, "/step/steps", 6),
                       "GradientEs: saved step count = 6 must equal iteration = 7 (one step per iteration)");
  ExpectRefusedAndKept(*b, Edited(saved, "/iteration", 8),
                       "GradientEs: saved step count = 7 must equal iteration = 8");
  // 7 pushes into an archive of 4: full, the next slot 7 mod 4 = 3.
  ExpectRefusedAndKept(
      *b, Edited(saved, "/sampler/observed", 6),
      "SelfGuidedSampler: saved archive has size 4 and next slot 3 after observed = 6 estimates, "
      "expected size 4 and next slot 2");
  ExpectRefusedAndKept(
      *b, Edited(saved, "/sampler/observed", 3),
      "SelfGuidedSampler: saved archive has size 4 and next slot 3 after observed = 3 estimates, "
      "expected size 3 and next slot 3");
  b->LoadState(Edited(saved, "/sampler/observed", 11));  // as many as 7: a sampler may observe before use
  EXPECT_EQ(b->iteration(), 7);
}

// Finite values 1e308 and -1e308 give an infinite estimate: Tell throws and leaves everything as it was,
// still waiting for the values of the same Ask.
TEST(GradientEs, OverflowingTellChangesNothing) {
  auto es = MakeVanillaEs(Eigen::VectorXd::Ones(kN), VanillaEsOptions{}, Table());
  const int m = es->Ask().size();
  nlohmann::json before, after;
  es->SaveState(&before);
  std::vector<double> values(static_cast<size_t>(m), 1.0);
  values[0] = 1e308;
  values[1] = -1e308;
  EXPECT_THROW(es->Tell(values), NonFiniteUpdate);
  es->SaveState(&after);
  EXPECT_EQ(after.dump(), before.dump());
  values[0] = values[1] = 1.0;
  es->Tell(values);
  EXPECT_EQ(es->iteration(), 1);
  es->AskProbe(0);
  values[0] = 1e308;
  values[1] = -1e308;
  const Eigen::VectorXd probe = es->ProbeEstimate(values);  // non-finite, of size n
  EXPECT_EQ(probe.size(), kN);
  EXPECT_FALSE(probe.allFinite());
}

// A table of n entries holds one slice of n: every direction would be the same vector.
TEST(GradientEs, NoiseTableWithTooFewDistinctSlicesIsRejected) {
  const int n = static_cast<int>(NoiseTable::kBlockSize);
  VanillaEsOptions o;
  o.es.noise_table_size = n;
  try {
    MakeVanillaEs(Eigen::VectorXd::Zero(n), o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("noise_table_size = 65536 (65536 entries in whole blocks) gives only 1 "
                                   "distinct directions of n = 65536"),
        std::string::npos)
        << e.what();
  }
  EXPECT_EQ(DistinctSlices(4, 2), 3);                    // starts 0, 2, 1, then 0 again
  EXPECT_EQ(DistinctSlices(2 * 300 - 1 + 300, 300), 2);  // span 600: starts 0, 300, 0
  EXPECT_EQ(DistinctSlices(299, 300), 0);
  o.es.noise_table_size = 50 * 1000;  // num_directions x n entries always suffice
  EXPECT_NO_THROW(MakeVanillaEs(Eigen::VectorXd::Zero(1000), o));
}

TEST(GradientEs, DefaultNoiseTableIsSizedToTheDimension) {
  for (const int n : {200, 1000, 3000}) {
    VanillaEsOptions o;
    o.es.seed = 5;
    ASSERT_EQ(o.es.noise_table_size, 0);
    auto es = MakeVanillaEs(Eigen::VectorXd::Zero(n), o);
    EXPECT_EQ(es->noise_table().size(), NoiseTable::SizeFor(n)) << n;
  }
  VanillaEsOptions o;
  o.es.noise_table_size = 3 * NoiseTable::kBlockSize;
  EXPECT_EQ(MakeVanillaEs(Eigen::VectorXd::Zero(1000), o)->noise_table().size(), 3 * NoiseTable::kBlockSize);
}

TEST(GradientEs, TellChecksItsInput) {
  auto es = MakeVanillaEs(Eigen::VectorXd::Zero(kN), VanillaEsOptions{}, Table());
  EXPECT_THROW(es->Tell(std::vector<double>(100, 0.0)), std::logic_error);  // no Ask yet
  es->Ask();
  EXPECT_THROW(es->Tell(std::vector<double>(3, 0.0)), std::invalid_argument);
}

TEST(GradientEs, InvalidOptionsThrowNamingFieldAndValue) {
  auto message = [](GradientEsOptions es, StepOptions step = {},
                    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(kN)) {
    return testing::InvalidArgumentMessage([&] { MakeVanillaEs(x0, VanillaEsOptions{es, step}, Table()); });
  };
  GradientEsOptions o;
  o.sigma = 0.0;
  EXPECT_EQ(message(o), "GradientEsOptions: sigma = 0 must be a finite number > 0");
  o = {};
  o.sigma = -1.0;
  EXPECT_EQ(message(o), "GradientEsOptions: sigma = -1 must be a finite number > 0");
  o = {};
  o.num_directions = 0;
  EXPECT_EQ(message(o), "GradientEsOptions: num_directions = 0 must be >= 1");
  o = {};
  o.num_elite = 51;
  EXPECT_EQ(message(o), "GradientEsOptions: num_elite = 51 must be in [0, num_directions = 50]");
  StepOptions s;
  s.learning_rate = -0.1;
  EXPECT_EQ(message({}, s), "StepOptions: learning_rate = -0.1 must be a finite number > 0");
  EXPECT_EQ(message({}, {}, Eigen::VectorXd()), "GradientEs: x0 is empty");
}

// A normalization cast in from an integer would scale directions as Gaussian ones while ToString named it
// exact-norm.
TEST(GradientEs, NormalizationOutsideTheEnumIsRefusedNamingTheValue) {
  GradientEsOptions o;
  o.normalization = static_cast<Normalization>(9);
  Refusal why;
  EXPECT_FALSE(o.IsValid(kN, &why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "normalization", "9",
                                   "is not a Normalization (gaussian or exact-norm)", "normalization"));
  try {
    MakeVanillaEs(Eigen::VectorXd::Zero(kN), VanillaEsOptions{o, {}}, Table());
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.type(), "GradientEsOptions");
    EXPECT_EQ(e.field(), "normalization");
    EXPECT_EQ(e.value(), "9");
  }
  StepOptions step;
  step.kind = static_cast<StepKind>(3);
  EXPECT_THROW(MakeVanillaEs(Eigen::VectorXd::Zero(kN), VanillaEsOptions{{}, step}, Table()),
               std::invalid_argument);
  o.normalization = Normalization::kExactNorm;
  EXPECT_TRUE(o.IsValid(kN, &why));
}

// What a user's sampler gets wrong while it is armed.
enum class Fault {
  kNone,
  kNormalization,     // passes on a request whose normalization names no enumerator
  kOrigin,            // origin[2] names no enumerator
  kScale,             // scale[1] is NaN
  kNullRaw,           // raw[3] is null
  kTooFew,            // one direction fewer than asked for
  kShortScale,        // scale one entry shorter than raw
  kNoDirections,      // NumDirections says 0
  kNonFiniteEntry,    // entry 3 of direction 1 is NaN
  kNonFiniteInverse,  // Sigma^-1 v is NaN
};

// A sampler with a bug: it draws as IsotropicSampler does (copied into the set's buffer, as a sampler that
// computes its directions would), then gets *fault wrong.
class FaultySampler final : public DirectionSampler {
 public:
  FaultySampler(int n, const Fault* fault) : n_(n), fault_(fault) {}
  std::string name() const override { return "faulty"; }
  int NumDirections(int requested) const override { return *fault_ == Fault::kNoDirections ? 0 : requested; }
  void Sample(const SampleRequest& request, DirectionSet* out) override {
    SampleRequest own = request;
    if (*fault_ == Fault::kNormalization) own.normalization = static_cast<Normalization>(7);
    IsotropicSampler(n_).Sample(own, out);
    out->buffer.resize(n_, out->size());
    for (int i = 0; i < out->size(); ++i) {
      out->buffer.col(i) = out->Raw(i, n_);
      out->raw[i] = out->buffer.col(i).data();
    }
    if (*fault_ == Fault::kOrigin) out->origin[2] = static_cast<Origin>(7);
    if (*fault_ == Fault::kScale) out->scale[1] = std::numeric_limits<double>::quiet_NaN();
    if (*fault_ == Fault::kNullRaw) out->raw[3] = nullptr;
    if (*fault_ == Fault::kTooFew) {
      out->raw.pop_back();
      out->scale.pop_back();
      out->origin.pop_back();
    }
    if (*fault_ == Fault::kShortScale) out->scale.pop_back();
    if (*fault_ == Fault::kNonFiniteEntry) out->buffer(3, 1) = std::numeric_limits<double>::quiet_NaN();
  }
  void ApplyInverseCovariance(Origin, Eigen::Ref<Eigen::VectorXd> v) const override {
    if (*fault_ == Fault::kNonFiniteInverse) v.setConstant(std::numeric_limits<double>::quiet_NaN());
  }

 private:
  int n_;
  const Fault* fault_;
};

std::unique_ptr<GradientEs> FaultyEs(const Fault* fault, bool inverse_covariance = false) {
  GradientEsOptions o;
  o.seed = 6;
  o.num_directions = 5;
  o.sigma = 0.1;
  o.inverse_covariance = inverse_covariance;
  StepOptions step;
  step.learning_rate = 1e-2;
  return std::make_unique<GradientEs>(InitialPoint(3, kN), o, std::make_unique<FaultySampler>(kN, fault),
                                      step, Table());
}

using testing::ExpectRefused;

// The state s saves, as CBOR (which keeps NaN and infinities apart).
std::vector<std::uint8_t> Saved(const Strategy& s) {
  nlohmann::json state;
  s.SaveState(&state);
  return nlohmann::json::to_cbor(state);
}

// What a user's sampler writes is checked before the strategy uses it: a bad set is refused naming the field
// and value, and Ask (or AskProbe) leaves everything as it was, the directions of the Ask before it included,
// so that its values can still be told. Before, the set was used as it came: an origin or normalization cast
// in from an integer counted as neither subspace nor exact-norm, a NaN scale surfaced as an overflow of the
// values, and a null or missing direction was read anyway.
TEST(GradientEs, BadSamplerOutputIsRefusedAndChangesNothing) {
  const Sphere f(kN);
  struct Case {
    Fault fault;
    std::string what;
    bool from_sampler = true;  // the message ends ", from sampler 'faulty' at iteration T"
  };
  for (const Case& c : std::vector<Case>{
           {Fault::kNormalization,
            "SampleRequest: normalization = 7 is not a Normalization (gaussian or exact-norm)", false},
           {Fault::kOrigin, "DirectionSet: origin[2] = 7 is not an Origin (full, subspace or complement)"},
           {Fault::kScale, "DirectionSet: scale[1] = nan must be finite"},
           {Fault::kNullRaw, "DirectionSet: raw[3] is null"},
           {Fault::kTooFew, "DirectionSet: raw has 4 entries for the 5 directions asked for"},
           {Fault::kShortScale, "DirectionSet: scale has 4 entries for 5 directions"},
           {Fault::kNoDirections, "DirectionSampler: NumDirections(5) = 0 must be >= 1"}}) {
    SCOPED_TRACE(c.what);
    const auto expected = [&c](int iteration) {
      return c.what + (c.from_sampler ? ", from sampler 'faulty' at iteration " + Str(iteration) : "");
    };
    Fault fault = Fault::kNone, never = Fault::kNone;
    auto es = FaultyEs(&fault), twin = FaultyEs(&never);
    WarmUp(*es, f, 2);
    WarmUp(*twin, f, 2);
    const std::vector<double> values = Values(f, es->Ask());
    twin->Ask();
    const std::vector<std::uint8_t> before = Saved(*es);
    const std::vector<const double*> asked = es->directions().raw;
    const Eigen::MatrixXd buffer = es->directions().buffer;
    fault = c.fault;
    ExpectRefused([&] { es->Ask(); }, expected(2));
    ExpectRefused([&] { es->AskProbe(1); }, expected(2));
    EXPECT_EQ(Saved(*es), before);
    EXPECT_EQ(es->directions().raw, asked);
    EXPECT_EQ(es->directions().buffer, buffer);
    EXPECT_EQ(es->info().num_directions, 5);
    // The Ask before the refused one is answered as if nothing had happened in between.
    es->Tell(values);
    twin->Tell(values);
    EXPECT_EQ(Saved(*es), Saved(*twin));
    // With no batch waiting for its values, a refused Ask leaves none to answer.
    ExpectRefused([&] { es->Ask(); }, expected(3));
    EXPECT_EQ(Saved(*es), Saved(*twin));
    EXPECT_EQ(es->info().num_directions, 5);
    EXPECT_THROW(es->Tell(values), std::logic_error);
    fault = Fault::kNone;
    WarmUp(*es, f, 1);
    WarmUp(*twin, f, 1);
    EXPECT_EQ(Saved(*es), Saved(*twin));
  }
  Fault none = Fault::kNoDirections;
  ExpectRefused([&] { FaultyEs(&none); },
                "DirectionSampler: NumDirections(5) = 0 must be >= 1, from sampler 'faulty'");
}

// The entries of the directions are not read at Ask (a pass over all of them would cost as much as the
// estimate): a non-finite entry is found at Tell, where a pair of non-finite values was left out without a
// word, and a kept one made the estimate NaN, reported as values that overflow (NonFiniteUpdate).
TEST(GradientEs, NonFiniteDirectionEntriesAreRefusedAtTellAndChangeNothing) {
  const Sphere f(kN);
  const std::string expected =
      "DirectionSet: raw[1][3] = nan must be finite, from sampler 'faulty' at iteration 2";
  Fault fault = Fault::kNone;
  auto es = FaultyEs(&fault);
  WarmUp(*es, f, 2);
  fault = Fault::kNonFiniteEntry;
  std::vector<double> values = Values(f, es->Ask());
  ASSERT_TRUE(std::isnan(values[2]) && std::isnan(values[3]));  // the objective's NaN: the pair is skipped
  const std::vector<std::uint8_t> before = Saved(*es);
  ExpectRefused([&] { es->Tell(values); }, expected);
  EXPECT_EQ(Saved(*es), before);
  values[2] = 1.0;  // an objective that answers a NaN point with a number: the pair is kept
  values[3] = 2.0;
  ExpectRefused([&] { es->Tell(values); }, expected);
  EXPECT_EQ(Saved(*es), before);
  std::vector<double> probe = Values(f, es->AskProbe(0));
  ExpectRefused([&] { es->ProbeEstimate(probe); }, expected);
  probe[2] = 1.0;
  probe[3] = 2.0;
  ExpectRefused([&] { es->ProbeEstimate(probe); }, expected);
  // Still waiting for the values of the same Ask: finite directions from here on.
  fault = Fault::kNone;
  values = Values(f, es->Ask());
  es->Tell(values);
  EXPECT_EQ(es->iteration(), 3);
  EXPECT_TRUE(es->current().allFinite());
}

// A non-finite Sigma^-1 v is not refused as the sampler's: the library's samplers make one from finite
// directions when their weights are extreme (Guided ES's 1 / a for an a near 0), and Tell's NonFiniteUpdate,
// which Minimize ends the run with, says what happened; the state is left as it was.
TEST(GradientEs, NonFiniteInverseCovarianceIsANonFiniteUpdate) {
  const Sphere f(kN);
  Fault fault = Fault::kNone;
  auto es = FaultyEs(&fault, /*inverse_covariance=*/true);
  WarmUp(*es, f, 2);
  fault = Fault::kNonFiniteInverse;
  const std::vector<double> values = Values(f, es->Ask());
  const std::vector<std::uint8_t> before = Saved(*es);
  EXPECT_THROW(es->Tell(values), NonFiniteUpdate);
  EXPECT_EQ(Saved(*es), before);
  fault = Fault::kNone;
  es->Tell(values);
  EXPECT_EQ(es->iteration(), 3);
}

}  // namespace
}  // namespace sges
