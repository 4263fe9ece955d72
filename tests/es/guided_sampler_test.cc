#include "sges/es/guided_sampler.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "edited_state.h"
#include "es/es_test_util.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/es/isotropic_sampler.h"
#include "sges/es/tall_product.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

constexpr int kN = 10;
constexpr int kK = 2;

void Feed(DirectionSampler& s, const Eigen::VectorXd& g, std::int64_t iteration) {
  DirectionSet none;
  SamplerFeedback fb;
  fb.iteration = iteration;
  fb.directions = &none;
  fb.estimate = &g;
  s.Observe(fb);
}

GuidedOptions Options(double a) {
  GuidedOptions o;
  o.subspace_dim = kK;
  o.warmup = kK;
  o.isotropic_weight = a;
  return o;
}

// A sampler past its warm-up, guided by kK random estimates.
GuidedSampler ReadySampler(double a) {
  GuidedSampler s(kN, Options(a));
  for (int i = 0; i < kK; ++i) Feed(s, InitialPoint(700 + i, kN), i);
  EXPECT_TRUE(s.subspace_active());
  return s;
}

// Draws `batches` batches of 50 directions (scaled) as columns.
Eigen::MatrixXd Draw(DirectionSampler& s, const NoiseTable& table, Normalization norm, int batches) {
  Eigen::MatrixXd out(kN, 50 * batches);
  for (int b = 0; b < batches; ++b) {
    const DirectionSet set = testing::DrawSet(s, table, static_cast<std::uint64_t>(b), 50, norm);
    EXPECT_EQ(set.size(), 50);
    for (int i = 0; i < set.size(); ++i) out.col(50 * b + i) = set.scale[i] * set.Raw(i, kN);
  }
  return out;
}

const NoiseTable& Table() {
  static const NoiseTable table(17, std::int64_t{1} << 22);
  return table;
}

// The empirical second moment E[eps eps^T] over 40000 draws matches a I + (n (1 - a) / k) U U^T. Each of
// the 100 entries must lie within 5 of its own standard errors (estimated from the draws as
// sd(eps_i eps_j) / sqrt(m)); for asymptotically normal entry means a false failure has probability
// below 100 * 6e-7 < 1e-4. Their trace, E|eps|^2, must be n within 5 standard errors too.
TEST(GuidedSampler, SecondMomentMatchesTheGuidedCovariance) {
  for (double a : {0.5, 0.2}) {
    GuidedSampler s = ReadySampler(a);
    const Eigen::MatrixXd eps = Draw(s, Table(), Normalization::kGaussian, 800);
    const double m = static_cast<double>(eps.cols());
    const Eigen::MatrixXd u = s.Basis();
    ASSERT_EQ(u.cols(), kK);
    const Eigen::MatrixXd sigma =
        a * Eigen::MatrixXd::Identity(kN, kN) + (kN * (1.0 - a) / kK) * u * u.transpose();
    testing::ExpectSecondMomentNear(eps, sigma, a);
    const Eigen::ArrayXd sq = eps.colwise().squaredNorm().array();
    const double se = std::sqrt((sq - sq.mean()).square().sum() / (m - 1) / m);
    EXPECT_NEAR(sq.mean(), kN, 5 * se) << "a = " << a;
  }
}

// The noise of an iteration's m directions is one table slice of m (r + n) entries, the one TableSlices
// gives the first direction at that length (never past the table's end): direction i's z is entries
// [i r, (i + 1) r), its e column i of the n x m panel-major block that follows. A slice longer than the table
// (here 7000 directions on the smallest table, one block of 2^16) wraps around it from a start anywhere in
// the table, drawn per iteration (the iterations once all started at entry 0).
TEST(GuidedSampler, NoiseIsOneSliceOfZThenPanelMajorE) {
  const double a = 0.5;
  const NoiseTable table(17, 1);
  GuidedSampler s = ReadySampler(a);
  const Eigen::MatrixXd u = s.Basis();
  for (int m : {50, 7000}) {
    for (std::uint64_t stream : {0, 1, 2}) {
      SampleRequest req;
      req.seed = 3;
      req.count = m;
      req.table = &table;
      req.stream = stream;
      const std::int64_t entries = std::int64_t{m} * (kK + kN);
      const bool wraps = entries > table.size();
      const std::int64_t start = TableSlices(req, wraps ? 1 : static_cast<int>(entries)).offset(0);
      if (wraps) {
        EXPECT_LT(start, table.size());
        EXPECT_NE(start, TableSlices(req, static_cast<int>(table.size())).offset(0)) << stream;  // not 0
      } else {
        EXPECT_LE(start + entries, table.size());
      }
      auto entry = [&](std::int64_t q) { return *table.data((start + q) % table.size()); };
      DirectionSet set;
      s.Sample(req, &set);
      ASSERT_EQ(set.size(), m);
      for (int i = 0; i < m; ++i) {
        Eigen::VectorXd z(kK), e(kN);
        for (int l = 0; l < kK; ++l) z(l) = entry(std::int64_t{i} * kK + l);
        for (int j = 0; j < kN; ++j) e(j) = entry(std::int64_t{m} * kK + PanelOffset(j, i, kN, m));
        const Eigen::VectorXd expected = std::sqrt(a) * e + std::sqrt(kN * (1.0 - a) / kK) * (u * z);
        ASSERT_LT((set.Raw(i, kN) - expected).cwiseAbs().maxCoeff(), 1e-12)
            << "m " << m << " stream " << stream << " i " << i;
      }
    }
  }
}

TEST(GuidedSampler, ExactNormDirectionsHaveNormSqrtN) {
  GuidedSampler s = ReadySampler(0.5);
  const Eigen::MatrixXd eps = Draw(s, Table(), Normalization::kExactNorm, 2);
  for (int i = 0; i < eps.cols(); ++i) EXPECT_NEAR(eps.col(i).norm(), std::sqrt(double(kN)), 1e-12);
}

TEST(GuidedSampler, WarmupDrawsExactlyWhatVanillaEsDraws) {
  GuidedSampler s(kN, Options(0.5));
  IsotropicSampler iso(kN);
  for (int t = 0; t < kK; ++t) {
    EXPECT_FALSE(s.subspace_active());
    EXPECT_EQ(s.alpha(), 0.0);
    EXPECT_EQ(Draw(s, Table(), Normalization::kGaussian, 1), Draw(iso, Table(), Normalization::kGaussian, 1));
    Feed(s, InitialPoint(800 + t, kN), t);
  }
  EXPECT_TRUE(s.subspace_active());
  EXPECT_EQ(s.alpha(), 0.5);
  EXPECT_NE(Draw(s, Table(), Normalization::kGaussian, 1), Draw(iso, Table(), Normalization::kGaussian, 1));
}

// With a = 0 every direction lies in the guiding subspace, so where the directions live shows which
// subspace guides: the surrogates' span as soon as they are given (no warm-up), the archive's otherwise.
TEST(GuidedSampler, SurrogateGradientsReplaceTheArchiveWhenGiven) {
  GuidedSampler s(kN, Options(0.0));
  Eigen::MatrixXd surrogates(kN, 3);
  surrogates << InitialPoint(1, kN), Eigen::VectorXd::Zero(kN),
      InitialPoint(2, kN);  // a zero column is ignored
  s.SetSurrogates(surrogates);
  EXPECT_TRUE(s.has_surrogates());
  EXPECT_TRUE(s.subspace_active());
  EXPECT_EQ(s.subspace_rank(), 2);
  auto residual_outside = [](const Eigen::MatrixXd& eps, const Eigen::MatrixXd& span) {
    const Eigen::MatrixXd q =
        span.householderQr().householderQ() * Eigen::MatrixXd::Identity(kN, span.cols());
    return (eps - q * (q.transpose() * eps)).norm() / eps.norm();
  };
  Eigen::MatrixXd span(kN, 2);
  span << InitialPoint(1, kN), InitialPoint(2, kN);
  EXPECT_LT(residual_outside(Draw(s, Table(), Normalization::kGaussian, 1), span), 1e-12);

  // Estimates fill the archive meanwhile, but the surrogates keep guiding.
  Eigen::MatrixXd estimates(kN, kK);
  for (int t = 0; t < kK; ++t) {
    estimates.col(t) = InitialPoint(900 + t, kN);
    Feed(s, estimates.col(t), t);
  }
  EXPECT_LT(residual_outside(Draw(s, Table(), Normalization::kGaussian, 1), span), 1e-12);
  s.ClearSurrogates();
  EXPECT_FALSE(s.has_surrogates());
  EXPECT_LT(residual_outside(Draw(s, Table(), Normalization::kGaussian, 1), estimates), 1e-12);
  EXPECT_GT(residual_outside(Draw(s, Table(), Normalization::kGaussian, 1), span), 0.1);
}

// Only the surrogates' directions matter: scaled to 1e-200 or 1e200 they guide exactly as at norm ~1 (the
// plain norm underflowed to 0 and dropped them, or overflowed to inf and pushed zeros).
TEST(GuidedSampler, SurrogatesOfExtremeNormGuideAsAtAnOrdinaryOne) {
  Eigen::MatrixXd surrogates(kN, 2);
  surrogates << InitialPoint(1, kN), InitialPoint(2, kN);
  GuidedSampler plain(kN, Options(0.5));
  plain.SetSurrogates(surrogates);
  ASSERT_EQ(plain.subspace_rank(), 2);
  for (const double scale : {1e-200, 1e200}) {
    GuidedSampler s(kN, Options(0.5));
    s.SetSurrogates(scale * surrogates);
    EXPECT_EQ(s.subspace_rank(), 2) << scale;
    EXPECT_LT((s.Basis() - plain.Basis()).cwiseAbs().maxCoeff(), 1e-12) << scale;
  }
}

TEST(GuidedSampler, SurrogateCallbackIsAskedAtEveryIteration) {
  GuidedOptions o = Options(0.0);
  std::vector<std::int64_t> asked;
  o.surrogates = [&asked](std::int64_t iteration) {
    asked.push_back(iteration);
    return iteration == 0 ? Eigen::MatrixXd(InitialPoint(5, kN)) : Eigen::MatrixXd(kN, 0);
  };
  GuidedSampler s(kN, o);
  const Eigen::MatrixXd first = Draw(s, Table(), Normalization::kGaussian, 1);  // stream 0
  const Eigen::VectorXd dir = InitialPoint(5, kN).normalized();
  EXPECT_NEAR((first - dir * (dir.transpose() * first)).norm(), 0.0, 1e-12 * first.norm());
  // An empty answer falls back to the archive, which is still warming up: plain full-space directions.
  DirectionSet set;
  SampleRequest req;
  req.seed = 3;
  req.stream = 1;
  req.count = 5;
  req.table = &Table();
  s.Sample(req, &set);
  EXPECT_FALSE(s.has_surrogates());
  EXPECT_EQ(set.origin[0], Origin::kFullSpace);
  EXPECT_EQ(asked, (std::vector<std::int64_t>{0, 1}));
}

TEST(GuidedSampler, InverseCovarianceUndoesTheCovariance) {
  for (double a : {0.5, 0.0}) {
    GuidedSampler s = ReadySampler(a);
    const Eigen::MatrixXd u = s.Basis();
    const Eigen::MatrixXd sigma =
        a * Eigen::MatrixXd::Identity(kN, kN) + (kN * (1.0 - a) / kK) * u * u.transpose();
    // For a = 0 the pseudo-inverse is used, which undoes Sigma on span(U) only.
    const Eigen::VectorXd v =
        a > 0 ? Eigen::VectorXd(InitialPoint(11, kN)) : Eigen::VectorXd(u * Eigen::Vector2d(1, -2));
    Eigen::VectorXd w = sigma * v;
    s.ApplyInverseCovariance(Origin::kFullSpace, w);
    EXPECT_LT((w - v).norm(), 1e-12 * v.norm()) << "a = " << a;
  }
}

TEST(GuidedSampler, SaveLoadRestoresArchiveAndSurrogates) {
  GuidedSampler a = ReadySampler(0.5);
  Eigen::MatrixXd surrogates(kN, 1);
  surrogates.col(0) = InitialPoint(42, kN);
  a.SetSurrogates(surrogates);
  nlohmann::json state;
  a.SaveState(&state);
  GuidedSampler b(kN, Options(0.5));
  b.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_TRUE(b.has_surrogates());
  EXPECT_EQ(Draw(a, Table(), Normalization::kGaussian, 2), Draw(b, Table(), Normalization::kGaussian, 2));
  a.ClearSurrogates();
  a.SaveState(&state);
  b.LoadState(nlohmann::json::parse(state.dump()));
  EXPECT_FALSE(b.has_surrogates());
  EXPECT_EQ(Draw(a, Table(), Normalization::kGaussian, 2), Draw(b, Table(), Normalization::kGaussian, 2));
}

TEST(GuidedSampler, LoadStateRefusesANegativeCountOrARingOutOfPlace) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  GuidedSampler a = ReadySampler(0.5);
  nlohmann::json saved;
  a.SaveState(&saved);
  GuidedSampler b(kN, Options(0.5));
  ExpectRefusedAndKept(b, Edited(saved, "/observed", -4), "GuidedSampler: saved observed = -4 must be >= 0");
  ExpectRefusedAndKept(b, Edited(saved, "/archive/capacity", 0), "GradientArchive: saved archive is");
  GuidedSampler empty(kN, Options(0.5));
  nlohmann::json start;
  empty.SaveState(&start);
  ExpectRefusedAndKept(b, Edited(start, "/archive/next", 1),
                       "GradientArchive: saved next = 1 must equal size = 0 until the archive is full");
  b.LoadState(start);  // an empty archive loads
  EXPECT_EQ(b.archive().size(), 0);
}

// One estimate is pushed per observed iteration: an archive that does not hold what the count says is
// refused, and a malformed surrogate archive (read after the main one) leaves the sampler as it was.
TEST(GuidedSampler, LoadStateRefusesAnArchiveThatDisagreesWithTheCount) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  GuidedSampler a = ReadySampler(0.5);
  ASSERT_EQ(a.archive().size(), kK);
  nlohmann::json saved;
  a.SaveState(&saved);
  GuidedSampler b(kN, Options(0.5));
  Feed(b, InitialPoint(900, kN), 0);
  ExpectRefusedAndKept(
      b, Edited(saved, "/observed", kK - 1),
      "GuidedSampler: saved archive has size 2 and next slot 0 after observed = 1 estimates, "
      "expected size 1 and next slot 1");
  ExpectRefusedAndKept(b, Edited(saved, "/observed", kK + 1), "expected size 2 and next slot 1");
  // A surrogate archive without its capacity: a json exception here (GradientEs::LoadState turns it into an
  // invalid_argument), thrown before anything is assigned.
  nlohmann::json before, after;
  b.SaveState(&before);
  EXPECT_ANY_THROW(b.LoadState(Edited(saved, "/surrogates", nlohmann::json::object())));
  b.SaveState(&after);
  EXPECT_EQ(nlohmann::json::to_cbor(after), nlohmann::json::to_cbor(before));
  b.LoadState(Edited(saved, "/observed", 2 * kK));  // full twice over: the next slot is 0 again
  EXPECT_EQ(b.archive().size(), kK);
}

TEST(GuidedSampler, InvalidOptionsThrowNamingFieldAndValue) {
  auto message = [](GuidedOptions o, int n = kN) {
    return testing::InvalidArgumentMessage([&] { GuidedSampler s(n, o); });
  };
  GuidedOptions o = Options(1.5);
  EXPECT_EQ(message(o), "GuidedOptions: isotropic_weight = 1.5 must be in [0, 1]");
  o = Options(0.5);
  o.subspace_dim = 0;
  EXPECT_EQ(message(o), "GuidedOptions: subspace_dim = 0 must be >= 1");
  o = Options(0.5);
  o.warmup = 1;
  EXPECT_EQ(message(o),
            "GuidedOptions: warmup = 1 must be >= subspace_dim = " + std::to_string(o.subspace_dim));
  o = Options(0.5);
  o.subspace_dim = o.warmup = 1'000'000'000;  // rejected before anything is allocated
  EXPECT_EQ(message(o), "GuidedOptions: subspace_dim = 1000000000 must be < the dimension n = 10");
  GuidedSampler s(kN, Options(0.5));
  EXPECT_THROW(s.SetSurrogates(Eigen::MatrixXd::Ones(kN + 1, 1)), std::invalid_argument);
  EXPECT_THROW(s.SetSurrogates(Eigen::MatrixXd::Constant(kN, 1, NAN)), std::invalid_argument);
}

// Guided ES in the paper's scale at n (sigma = 0.01 / sqrt(n), eta = 0.5 / n) with P = 10, k = 10, seed 2016
// and a table of 2^20 entries.
GuidedEsOptions PaperScaleOptions(int n) {
  GuidedEsOptions o;
  o.es.seed = 2016;
  o.es.num_directions = 10;
  o.es.sigma = 0.01 / std::sqrt(double(n));
  o.es.noise_table_size = std::int64_t{1} << 20;
  o.sampler.subspace_dim = 10;
  o.sampler.warmup = 10;
  o.step.learning_rate = 0.5 / n;
  return o;
}

// Returns run options that stop after evaluations evaluations.
RunOptions Budget(std::int64_t evaluations) {
  RunOptions run;
  run.max_evaluations = evaluations;
  return run;
}

// One run in the paper's scale at n = 100 (sigma = 0.01 / sqrt(n), eta = 0.5 / n), P = 10, k = 10, 1e4
// evaluations from the seed's starting point (loss about 100). Measured: final loss 2.1e-5; the bar is 10x
// that, and still 25x below Vanilla ES with the same setting and seed (5.8e-3), so it also shows the
// guidance helps. Same run: sges run --algo ges --dim 100 --pop 10 --k 10 --budget 1e4 --seed 2016
// --noise-table 1048576.
TEST(GuidedEs, ConvergesOnSphere) {
  constexpr int n = 100;
  const Sphere f(n);
  GuidedEsOptions o = PaperScaleOptions(n);
  const RunOptions run = Budget(10'000);
  const RunResult r = Minimize(f, InitialPoint(2016, n), o, run);
  EXPECT_GT(r.history.front().loss, 50.0);
  EXPECT_LT(r.final_loss, 2.1e-4) << r.BriefReport();
}

// An iteration's noise longer than the table (here 50 x (2 + 2000) entries from one block of 65536) wraps
// around the table from a random start: a fresh one each iteration, not the table's first entry every time.
TEST(GuidedEs, NoiseLongerThanTheTableStartsAtANewPlaceEachIteration) {
  constexpr int n = 2000;
  const Sphere f(n);
  GuidedEsOptions o;
  o.es.num_directions = 50;
  o.es.noise_table_size = NoiseTable::kBlockSize;
  o.sampler.subspace_dim = 2;
  o.sampler.warmup = 2;
  o.sampler.isotropic_weight = 1.0;  // the directions are the table's e alone
  auto es = MakeGuidedEs(InitialPoint(1, n), o);
  std::vector<Eigen::VectorXd> first;
  for (int t = 0; t < 5; ++t) {
    const CandidateBatch& batch = es->Ask();
    if (t >= 2) {
      first.push_back(Eigen::Map<const Eigen::VectorXd>(batch.directions[0], n));
      for (const Eigen::VectorXd& earlier : std::span(first).first(first.size() - 1)) {
        EXPECT_LT(std::abs(earlier.dot(first.back())) / n, 0.1) << "iteration " << t;
      }
    }
    std::vector<double> values(static_cast<size_t>(batch.size()));
    SerialEvaluator().Evaluate(f, batch, values);
    es->Tell(values);
  }
  EXPECT_EQ(first.size(), 3u);
}

// What Guided ES is for: a surrogate gradient from outside. Here the surrogate is Sphere's exact gradient
// 2 x at the current iterate (through the callback), which beats the self-guided subspace by orders of
// magnitude on the same budget (measured: 4e-39 against 2.1e-5; the bar only asks for 100x).
TEST(GuidedEs, UsesSurrogateGradientsFromTheCallback) {
  constexpr int n = 100;
  const Sphere f(n);
  GuidedEsOptions o = PaperScaleOptions(n);
  const RunOptions run = Budget(10'000);
  SerialEvaluator ev;
  auto self_guided = MakeGuidedEs(InitialPoint(2016, n), o);
  const double self_guided_loss = Minimize(*self_guided, f, ev, run).final_loss;
  std::unique_ptr<GradientEs> es;
  o.sampler.surrogates = [&es](std::int64_t) { return Eigen::MatrixXd(2.0 * es->current()); };
  es = MakeGuidedEs(InitialPoint(2016, n), o);
  const RunResult r = Minimize(*es, f, ev, run);
  EXPECT_EQ(es->sampler().alpha(), 0.5);  // the surrogate subspace was in use from the first iteration
  EXPECT_LT(r.final_loss, self_guided_loss / 100) << r.final_loss << " vs " << self_guided_loss;
}

}  // namespace
}  // namespace sges
