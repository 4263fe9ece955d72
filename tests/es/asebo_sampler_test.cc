#include "sges/es/asebo_sampler.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "edited_state.h"
#include "es/es_test_util.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/es/isotropic_sampler.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

void Feed(AseboSampler& s, const Eigen::VectorXd& g) {
  DirectionSet none;
  SamplerFeedback fb;
  fb.directions = &none;
  fb.estimate = &g;
  s.Observe(fb);
}

AseboSamplerOptions Options(int k, int warmup) {
  AseboSamplerOptions o;
  o.subspace_dim = k;
  o.warmup = warmup;
  return o;
}

const NoiseTable& Table() {
  static const NoiseTable table(23, std::int64_t{1} << 22);
  return table;
}

// Draws `batches` batches of `count` directions (scaled) as columns.
Eigen::MatrixXd Draw(DirectionSampler& s, int n, int count, int batches,
                     Normalization norm = Normalization::kGaussian) {
  Eigen::MatrixXd out(n, count * batches);
  for (int b = 0; b < batches; ++b) {
    DirectionSet set;
    SampleRequest req;
    req.seed = 5;
    req.stream = static_cast<std::uint64_t>(b);
    req.count = count;
    req.table = &Table();
    req.normalization = norm;
    s.Sample(req, &set);
    for (int i = 0; i < set.size(); ++i) out.col(count * b + i) = set.scale[i] * set.Raw(i, n);
  }
  return out;
}

// Orthonormal basis of the span of m's columns.
Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& m) {
  return m.householderQr().householderQ() * Eigen::MatrixXd::Identity(m.rows(), m.cols());
}

// Estimates from a rank-3 subspace plus noise of relative size 1e-4: three components explain far more than
// 99.5% of the variance, so r is the floor min(min_components, rank) (the noise directions stay available:
// truncation keeps at least min_components eigenpairs).
TEST(AseboSampler, NumberOfDirectionsIsTheMinimumForALowRankHistory) {
  const int n = 50;
  const Eigen::MatrixXd basis =
      Orthonormal(Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(InitialPoint(3, n * 3).data(), n, 3)));
  for (int min_components : {10, 2}) {
    AseboSamplerOptions o = Options(20, 20);
    o.min_components = min_components;
    AseboSampler s(n, o);
    for (int t = 0; t < 40; ++t) {
      EXPECT_EQ(s.NumDirections(50), t < 20 ? 50 : std::max(3, min_components)) << "t = " << t;
      EXPECT_EQ(s.mode() == AseboMode::kWarmup, t < 20);
      Feed(s, basis * InitialPoint(100 + t, 3) + 1e-4 * InitialPoint(200 + t, n));
    }
    EXPECT_EQ(s.components(), std::max(3, min_components));
    EXPECT_EQ(s.NumDirections(50), std::max(3, min_components));
    // The top three components are the planted subspace.
    EXPECT_LT((basis - s.basis().leftCols(3) * (s.basis().leftCols(3).transpose() * basis)).norm(), 1e-3);
  }
}

// Estimates cycling through 30 orthogonal directions, 15 strong and 15 weak: the decayed covariance is
// diagonal in that basis with eigenvalues computed here in closed form, which need 15 components for
// 99.5%; the sampler must pick that r (and the reference count is checked to be 15 first).
TEST(AseboSampler, NumberOfDirectionsFollowsTheExplainedVariance) {
  const int n = 60, cycle = 30, pushes = 300, k = 20;
  const double lambda = 1.0 - 1.0 / k;
  auto amplitude = [](int j) { return j % 2 == 0 && j < 30 ? 1.0 + 0.02 * j : 0.02; };  // 15 strong, 15 weak
  std::vector<double> eig(cycle, 0.0);
  AseboSamplerOptions o = Options(k, 20);
  AseboSampler s(n, o);
  for (int t = 0; t < pushes; ++t) {
    const int j = t % cycle;
    Feed(s, amplitude(j) * Eigen::VectorXd::Unit(n, j));
    for (double& e : eig) e *= lambda;
    eig[static_cast<size_t>(j)] += (1 - lambda) * amplitude(j) * amplitude(j);
  }
  std::sort(eig.rbegin(), eig.rend());
  double total = 0.0;
  for (double e : eig) total += e;
  int expected = 0;
  for (double sum = 0.0; sum < 0.995 * total; ++expected) sum += eig[static_cast<size_t>(expected)];
  ASSERT_EQ(expected, 15);
  EXPECT_EQ(s.components(), expected);
  EXPECT_EQ(s.NumDirections(50), expected);
  // A looser threshold needs fewer, never fewer than min_components.
  o.threshold = 0.5;
  AseboSampler loose(n, o);
  for (int t = 0; t < pushes; ++t) Feed(loose, amplitude(t % cycle) * Eigen::VectorXd::Unit(n, t % cycle));
  EXPECT_EQ(loose.components(), 10);
}

// A sampler past its warm-up whose subspace is exactly span(e_0, e_1) (r = 2).
AseboSampler TwoDimensional(int n, AseboRatio ratio) {
  AseboSamplerOptions o = Options(5, 5);
  o.min_components = 2;
  o.ratio = ratio;
  o.fixed_norm = false;
  AseboSampler s(n, o);
  for (int t = 0; t < 5; ++t) Feed(s, (t % 2 == 0 ? 2.0 : 1.0) * Eigen::VectorXd::Unit(n, t % 2));
  EXPECT_EQ(s.components(), 2);
  EXPECT_EQ(s.mode(), AseboMode::kSubspace);
  return s;
}

// a after an estimate with in-subspace norm `in` and out-of-subspace norm `out`.
double WeightAfter(int n, AseboRatio ratio, double in, double out) {
  AseboSampler s = TwoDimensional(n, ratio);
  Feed(s, in * Eigen::VectorXd::Unit(n, 0) + out * Eigen::VectorXd::Unit(n, 5));
  return s.isotropic_weight();
}

// The ASEBO paper: more of the gradient outside the subspace -> more isotropic exploration (a grows).
// The SGES authors' baseline inverts the ratio, so there a falls instead.
TEST(AseboSampler, RatioOptionsMoveTheWeightInOppositeDirections) {
  const int n = 12;
  EXPECT_DOUBLE_EQ(WeightAfter(n, AseboRatio::kOutOverIn, 2.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(WeightAfter(n, AseboRatio::kOutOverIn, 1.0, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(WeightAfter(n, AseboRatio::kInOverOut, 2.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(WeightAfter(n, AseboRatio::kInOverOut, 1.0, 2.0), 0.5);
  EXPECT_GT(WeightAfter(n, AseboRatio::kOutOverIn, 1.0, 0.9),
            WeightAfter(n, AseboRatio::kOutOverIn, 1.0, 0.1));
  EXPECT_LT(WeightAfter(n, AseboRatio::kInOverOut, 1.0, 0.9),
            WeightAfter(n, AseboRatio::kInOverOut, 1.0, 0.1));
}

// "Out" is all of R^n outside span(U) (kFullSpace) or only the covariance's other eigenvectors (kHistory,
// the ASEBO code's PCA of past estimates). History: strong e_0, e_1 and a weak e_2 (0.14% of the variance),
// so U = span(e_0, e_1) and e_2 is the only other eigenvector; the estimate also has a part along e_5,
// which only kFullSpace counts.
TEST(AseboSampler, ComplementOptionChoosesWhatCountsAsOutside) {
  const int n = 12;
  for (AseboComplement complement : {AseboComplement::kFullSpace, AseboComplement::kHistory}) {
    AseboSamplerOptions o = Options(5, 5);
    o.min_components = 2;
    o.ratio = AseboRatio::kOutOverIn;
    o.complement = complement;
    o.truncation = 0.0;
    AseboSampler s(n, o);
    for (int t = 0; t < 4; ++t) Feed(s, (t % 2 == 0 ? 2.0 : 1.5) * Eigen::VectorXd::Unit(n, t % 2));
    Feed(s, 0.1 * Eigen::VectorXd::Unit(n, 2));
    ASSERT_EQ(s.components(), 2);
    ASSERT_EQ(s.covariance().rank(), 3);
    Eigen::VectorXd g = 2.0 * Eigen::VectorXd::Unit(n, 0) + 0.6 * Eigen::VectorXd::Unit(n, 2) +
                        0.8 * Eigen::VectorXd::Unit(n, 5);
    Feed(s, g);
    // The eigenvectors are e_0, e_1, e_2: in = 2, out = 0.6 (history) or 1.0 (full).
    EXPECT_NEAR(s.isotropic_weight(), complement == AseboComplement::kHistory ? 0.3 : 0.5, 1e-12)
        << ToString(complement);
  }
  EXPECT_EQ(AseboComplementFromString("history"), AseboComplement::kHistory);
  EXPECT_THROW(AseboComplementFromString("elsewhere"), std::invalid_argument);
}

// The empirical second moment over 40000 Gaussian-normalised draws matches a I + (n (1 - a) / r) U U^T,
// entry by entry within 5 standard errors (as in the Guided ES test; false-failure probability < 1e-4 per
// case), both for a <= 1 (independent subspace part) and for 1 < a < n / (n - r) (projected part).
TEST(AseboSampler, SecondMomentMatchesTheCovarianceOnBothSidesOfOne) {
  const int n = 12;
  for (double a : {0.3, 1.1}) {
    AseboSampler s = TwoDimensional(n, AseboRatio::kOutOverIn);
    s.set_isotropic_weight(a);
    ASSERT_EQ(s.mode(), AseboMode::kSubspace);
    const Eigen::MatrixXd eps = Draw(s, n, 50, 800);
    const Eigen::MatrixXd u = s.basis();
    const Eigen::MatrixXd sigma =
        a * Eigen::MatrixXd::Identity(n, n) + (n * (1.0 - a) / 2.0) * u * u.transpose();
    testing::ExpectSecondMomentNear(eps, sigma, a);
    // Sigma^-1 undoes Sigma.
    const Eigen::VectorXd v = InitialPoint(8, n);
    Eigen::VectorXd w = sigma * v;
    s.ApplyInverseCovariance(Origin::kFullSpace, w);
    EXPECT_LT((w - v).norm(), 1e-12 * v.norm());
  }
}

TEST(AseboSampler, FallsBackToIsotropicSamplingWhenTheCovarianceIsNotPositiveDefinite) {
  const int n = 12;  // r = 2: positive definite for 0 < a < 12 / 10
  for (double a :
       {1.25, 0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    AseboSampler s = TwoDimensional(n, AseboRatio::kInOverOut);
    s.set_isotropic_weight(a);
    EXPECT_EQ(s.mode(), AseboMode::kIsotropic) << "a = " << a;
    EXPECT_EQ(s.NumDirections(50), 2);
    EXPECT_EQ(s.alpha(), 0.0);
    IsotropicSampler iso(n);
    EXPECT_EQ(Draw(s, n, 4, 1), Draw(iso, n, 4, 1));
    Feed(s, InitialPoint(3, n));
    EXPECT_EQ(s.fallbacks(), 1);
  }
}

TEST(AseboSampler, FixedNormDirectionsHaveNormSqrtN) {
  const int n = 30;
  AseboSampler s(n, Options(5, 5));
  for (int t = 0; t < 12; ++t) {
    const Eigen::MatrixXd eps = Draw(s, n, s.NumDirections(7), 1);
    for (int i = 0; i < eps.cols(); ++i) ASSERT_NEAR(eps.col(i).norm(), std::sqrt(double(n)), 1e-12) << t;
    Feed(s, InitialPoint(60 + t, n));
  }
}

Eigen::VectorXd TimesPowerOfTwo(const Eigen::VectorXd& v, int e) {
  return v.unaryExpr([e](double x) { return std::ldexp(x, e); });
}

// Estimates near a 3-dimensional subspace with a large part outside it, so that both modes occur.
Eigen::VectorXd NearSubspace(int n, int t) {
  const Eigen::MatrixXd basis = Eigen::Map<const Eigen::MatrixXd>(InitialPoint(3, n * 3).data(), n, 3);
  return basis * InitialPoint(100 + t, 3) + (0.2 + 0.1 * (t % 4)) * InitialPoint(200 + t, n);
}

// Estimates of norm ~2^700 or ~2^-700, whose squared norms overflow or underflow (the covariance kept rank 0
// and every iteration fell back to isotropic sampling): the sampler picks the same r, U and a as for the
// same estimates at norm ~1 and draws the same directions, bit for bit, with either ratio and complement.
TEST(AseboSampler, ExtremeScalesDrawTheSameDirectionsBitForBit) {
  const int n = 30;
  for (const AseboComplement complement : {AseboComplement::kFullSpace, AseboComplement::kHistory}) {
    for (const AseboRatio ratio : {AseboRatio::kInOverOut, AseboRatio::kOutOverIn}) {
      for (const int e : {700, -700}) {
        AseboSamplerOptions o = Options(5, 5);
        o.min_components = 3;
        o.ratio = ratio;
        o.complement = complement;
        AseboSampler plain(n, o), scaled(n, o);
        int subspace = 0;
        const std::string what = ToString(complement) + " " + ToString(ratio) + " e = " + std::to_string(e);
        for (int t = 0; t < 30; ++t) {
          Feed(plain, NearSubspace(n, t));
          Feed(scaled, TimesPowerOfTwo(NearSubspace(n, t), e));
          ASSERT_EQ(scaled.mode(), plain.mode()) << what << ", t = " << t;
          ASSERT_EQ(scaled.components(), plain.components()) << what << ", t = " << t;
          ASSERT_EQ(scaled.isotropic_weight(), plain.isotropic_weight()) << what << ", t = " << t;
          ASSERT_EQ(scaled.basis(), plain.basis()) << what << ", t = " << t;
          ASSERT_EQ(Draw(scaled, n, scaled.NumDirections(7), 1), Draw(plain, n, plain.NumDirections(7), 1))
              << what << ", t = " << t;
          subspace += plain.mode() == AseboMode::kSubspace ? 1 : 0;
        }
        EXPECT_GT(subspace, 0) << what;
        EXPECT_EQ(scaled.fallbacks(), plain.fallbacks()) << what;
      }
    }
  }
}

// A sampler saved at an extreme scale (the covariance's exponent in its state) continues bit-identically.
TEST(AseboSampler, SaveLoadAtAnExtremeScaleContinuesBitIdentically) {
  const int n = 30;
  AseboSamplerOptions o = Options(5, 5);
  o.min_components = 3;
  AseboSampler a(n, o), b(n, o);
  for (int t = 0; t < 12; ++t) Feed(a, TimesPowerOfTwo(NearSubspace(n, t), 800));
  nlohmann::json state;
  a.SaveState(&state);
  ASSERT_GT(state.at("covariance").at("exponent").get<int>(), 800);
  b.LoadState(nlohmann::json::parse(state.dump()));
  for (int t = 12; t < 24; ++t) {
    Feed(a, TimesPowerOfTwo(NearSubspace(n, t), 800));
    Feed(b, TimesPowerOfTwo(NearSubspace(n, t), 800));
    ASSERT_EQ(b.mode(), a.mode()) << t;
    ASSERT_TRUE(std::isfinite(a.isotropic_weight())) << t;
    ASSERT_EQ(b.isotropic_weight(), a.isotropic_weight()) << t;
    ASSERT_EQ(Draw(b, n, b.NumDirections(7), 1), Draw(a, n, a.NumDirections(7), 1)) << t;
  }
  EXPECT_GE(a.components(), 3);
  EXPECT_EQ(b.basis(), a.basis());
}

std::vector<double> Values(const Objective& f, const CandidateBatch& batch) {
  std::vector<double> v(static_cast<size_t>(batch.size()));
  SerialEvaluator ev;
  ev.Evaluate(f, batch, v);
  return v;
}

AseboOptions SmallAsebo(std::uint64_t seed) {
  AseboOptions o;
  o.es.seed = seed;
  o.es.num_directions = 10;
  o.es.sigma = 0.01 / std::sqrt(100.0);
  o.es.noise_table_size = std::int64_t{1} << 20;
  o.sampler.subspace_dim = 10;
  o.sampler.warmup = 10;
  o.sampler.ratio = AseboRatio::kOutOverIn;
  o.step.learning_rate = 0.5 / 100;
  return o;
}

TEST(Asebo, SaveLoadContinuesBitIdentically) {
  const int n = 20;
  const Sphere f(n);
  auto table = NoiseTable::Shared(2, std::int64_t{1} << 20);
  auto a = MakeAsebo(InitialPoint(1, n), SmallAsebo(2), table);
  for (int t = 0; t < 25; ++t) a->Tell(Values(f, a->Ask()));
  nlohmann::json state;
  a->SaveState(&state);
  auto b = MakeAsebo(InitialPoint(1, n), SmallAsebo(2), table);
  b->LoadState(nlohmann::json::parse(state.dump()));
  for (int t = 0; t < 10; ++t) {
    a->Tell(Values(f, a->Ask()));
    b->Tell(Values(f, b->Ask()));
  }
  EXPECT_EQ(a->current(), b->current());
  EXPECT_EQ(a->info().num_directions, b->info().num_directions);
}

// An objective in odd units: values times 2^600 or 2^-600 and the learning rate times the inverse give
// estimates of norm ~2^600 or ~2^-600 and, step for step, the same directions and iterates bit for bit as
// the objective itself (before, the covariance kept rank 0 and every iteration sampled the full space).
TEST(Asebo, ObjectiveInOddUnitsFollowsTheSameIteratesBitForBit) {
  const int n = 20;
  const Sphere f(n);
  auto table = NoiseTable::Shared(2, std::int64_t{1} << 20);
  for (const int e : {600, -600}) {
    AseboOptions o = SmallAsebo(2);
    auto plain = MakeAsebo(InitialPoint(1, n), o, table);
    o.step.learning_rate = std::ldexp(o.step.learning_rate, -e);
    auto odd = MakeAsebo(InitialPoint(1, n), o, table);
    for (int t = 0; t < 40; ++t) {
      plain->Tell(Values(f, plain->Ask()));
      std::vector<double> v = Values(f, odd->Ask());
      for (double& x : v) x = std::ldexp(x, e);
      odd->Tell(v);
      ASSERT_EQ(odd->info().num_directions, plain->info().num_directions) << e << ", t = " << t;
      ASSERT_EQ(odd->current(), plain->current()) << e << ", t = " << t;
    }
    EXPECT_NE(plain->info().num_directions, 10);  // past the warm-up: r directions
  }
}

// Counts edited by hand into a saved state are refused, and the strategy stays as it was; a non-finite a,
// which the ratio can produce, loads.
TEST(Asebo, LoadStateRefusesCountsNoRunProduces) {
  using testing::Edited;
  using testing::ExpectRefusedAndKept;
  const int n = 20;
  const Sphere f(n);
  auto table = NoiseTable::Shared(2, std::int64_t{1} << 20);
  auto a = MakeAsebo(InitialPoint(1, n), SmallAsebo(2), table);
  for (int t = 0; t < 25; ++t) a->Tell(Values(f, a->Ask()));
  nlohmann::json saved;
  a->SaveState(&saved);
  auto b = MakeAsebo(InitialPoint(1, n), SmallAsebo(2), table);
  for (int t = 0; t < 3; ++t) b->Tell(Values(f, b->Ask()));
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/observed", -1),
                       "AseboSampler: saved observed = -1 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/fallbacks", 26),
                       "AseboSampler: saved fallbacks = 26 must be in [0, observed = 25]");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/fallbacks", -2), "saved fallbacks = -2");
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/covariance/pushes", -7),
                       "DecayedCovariance: saved pushes = -7 must be >= 0");
  ExpectRefusedAndKept(*b, Edited(saved, "/iteration", -1), "GradientEs: saved iteration = -1 must be >= 0");
  // One push per observed estimate (fewer if an eigen-update failed), never more.
  ExpectRefusedAndKept(*b, Edited(saved, "/sampler/covariance/pushes", 26),
                       "AseboSampler: saved covariance pushes = 26 must be <= observed = 25");
  b->LoadState(Edited(saved, "/sampler/covariance/pushes", 24));
  b->LoadState(Edited(saved, "/sampler/a", "inf"));
  EXPECT_EQ(b->sampler().alpha(), 0.0);  // isotropic fallback
}

TEST(AseboSampler, InvalidOptionsThrowNamingFieldAndValue) {
  auto message = [](AseboSamplerOptions o, int n = 20) {
    return testing::InvalidArgumentMessage([&] { AseboSampler s(n, o); });
  };
  AseboSamplerOptions o;
  o.threshold = 1.5;
  EXPECT_EQ(message(o), "AseboSamplerOptions: threshold = 1.5 must be in (0, 1]");
  o = {};
  o.min_components = 0;
  EXPECT_EQ(message(o), "AseboSamplerOptions: min_components = 0 must be >= 1");
  o = {};
  o.subspace_dim = 0;
  EXPECT_EQ(message(o), "AseboSamplerOptions: subspace_dim = 0 must be >= 1");
  o = {};
  o.warmup = 0;
  EXPECT_EQ(message(o), "AseboSamplerOptions: warmup = 0 must be >= 1");
  o = {};
  o.isotropic_weight0 = 0.0;
  EXPECT_EQ(message(o), "AseboSamplerOptions: isotropic_weight0 = 0 must be in (0, 1]");
  o = {};
  o.truncation = 1.0;
  EXPECT_EQ(message(o), "AseboSamplerOptions: truncation = 1 must be in [0, 1)");
  EXPECT_THROW(AseboRatioFromString("sideways"), std::invalid_argument);
}

// A ratio or complement cast in from an integer would silently act as out-over-in or history.
TEST(AseboSampler, RatioAndComplementOutsideTheirEnumsAreRefusedNamingTheValue) {
  auto message = [](AseboSamplerOptions o) {
    return testing::InvalidArgumentMessage([&] { AseboSampler s(20, o); });
  };
  AseboSamplerOptions o;
  o.ratio = static_cast<AseboRatio>(5);
  EXPECT_EQ(message(o), "AseboSamplerOptions: ratio = 5 is not an AseboRatio (in-over-out or out-over-in)");
  o = {};
  o.complement = static_cast<AseboComplement>(-3);
  EXPECT_EQ(message(o), "AseboSamplerOptions: complement = -3 is not an AseboComplement (full or history)");
  o.complement = AseboComplement::kHistory;
  o.ratio = AseboRatio::kOutOverIn;
  EXPECT_EQ(message(o), "");
}

// The bytes of heap memory handed out and not yet freed, by every thread: the chunks in use in malloc's
// arenas and those it mapped on their own (large blocks).
std::int64_t HeapBytesInUse() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<std::int64_t>(m.uordblks + m.hblkhd);
}

// n = 200000: an n x n covariance would need 320 GB, so running at all shows none is formed. What the
// sampler keeps is the factored covariance (DecayedCovariance: the basis B, n x m0 with m0 <= m + 16 for m
// stored eigenpairs (it is compacted beyond), in storage that grows by doubling, so less than
// 2 (m + 16) columns, and up to two n-vectors of scratch) and r x count matrices; a sample adds the
// directions' n x count buffer. So the heap in use, measured after every step beside what it was before the
// sampler existed, must stay within 8 n (2 (m + 16) + 4) bytes (m the largest rank yet, and two columns
// for the small matrices), and 8 n count more while the directions exist: 60-120 MB here, where n x n
// would be 320 GB and even an n x 200 matrix 320 MB.
TEST(AseboSampler, HugeDimensionHoldsOnlyTheFactoredCovariance) {
  const int n = 200'000;
  AseboSamplerOptions o = Options(10, 10);
  o.ratio = AseboRatio::kOutOverIn;
  const NoiseTable table(29, std::int64_t{1} << 20);
  Eigen::VectorXd g = InitialPoint(4, n), next(n);
  const std::int64_t before = HeapBytesInUse();
  AseboSampler s(n, o);
  int largest_rank = 0;
  const auto bound = [&](int count) {
    largest_rank = std::max(largest_rank, s.covariance().rank());
    return std::int64_t{8} * n * (2 * (largest_rank + 16) + 4 + count);
  };
  for (int t = 0; t < 20; ++t) {
    {
      DirectionSet set;
      SampleRequest req;
      req.seed = 5;
      req.stream = static_cast<std::uint64_t>(t);
      req.count = s.NumDirections(10);
      req.table = &table;
      s.Sample(req, &set);
      ASSERT_EQ(set.size(), req.count);
      EXPECT_LE(HeapBytesInUse() - before, bound(req.count)) << "iteration " << t << ", with the directions";
    }
    next = InitialPoint(100 + t, n);
    g = 0.9 * g + 0.1 * next;
    Feed(s, g);
    EXPECT_LE(HeapBytesInUse() - before, bound(0)) << "iteration " << t;
    EXPECT_LE(s.covariance().stored_columns(), s.covariance().rank() + 16) << "iteration " << t;
  }
  EXPECT_EQ(s.mode(), AseboMode::kSubspace);
  EXPECT_GE(s.components(), 10);
}

// One run in the paper's scale at n = 100 (sigma = 0.01 / sqrt(n), eta = 0.5 / n), P = 10 during the
// warm-up, k = 10, 2e4 evaluations, the ASEBO paper's ratio. Measured: final loss 0.041 from about 100;
// the bar is 10x that. Same run: sges run --algo asebo --asebo-ratio out-over-in --dim 100 --pop 10 --k 10
// --budget 2e4 --seed 2016 --noise-table 1048576.
TEST(Asebo, ConvergesOnSphere) {
  constexpr int n = 100;
  const Sphere f(n);
  RunOptions run;
  run.max_evaluations = 20'000;
  const RunResult r = Minimize(f, InitialPoint(2016, n), SmallAsebo(2016), run);
  EXPECT_GT(r.history.front().loss, 50.0);
  EXPECT_LT(r.final_loss, 0.40) << r.BriefReport();
}

// A ratio or complement cast in from an integer was named out-over-in or history, which parse as valid
// values; it is now named as invalid.
TEST(AseboSampler, ToStringNamesAValueOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<AseboRatio>(2)), "invalid AseboRatio (2)");
  EXPECT_EQ(ToString(static_cast<AseboComplement>(5)), "invalid AseboComplement (5)");
  EXPECT_THROW(AseboRatioFromString(ToString(static_cast<AseboRatio>(2))), std::invalid_argument);
  EXPECT_THROW(AseboComplementFromString(ToString(static_cast<AseboComplement>(5))), std::invalid_argument);
  for (AseboRatio r : {AseboRatio::kInOverOut, AseboRatio::kOutOverIn}) {
    EXPECT_EQ(AseboRatioFromString(ToString(r)), r);
  }
  for (AseboComplement c : {AseboComplement::kFullSpace, AseboComplement::kHistory}) {
    EXPECT_EQ(AseboComplementFromString(ToString(c)), c);
  }
}

}  // namespace
}  // namespace sges
