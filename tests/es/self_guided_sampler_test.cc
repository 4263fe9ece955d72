#include "sges/es/self_guided_sampler.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <nlohmann/json.hpp>
#include <tuple>

#include "es/es_test_util.h"
#include "refusal.h"
#include "sges/problems/functions.h"

namespace sges {
namespace {

constexpr int kN = 10;
constexpr int kK = 2;

// A sampler past its warm-up, with an archive of kK random estimates and a fixed alpha.
SelfGuidedSampler ReadySampler(Exploration exploration, double alpha) {
  SelfGuidedOptions o;
  o.subspace_dim = kK;
  o.warmup = kK;
  o.exploration = exploration;
  o.alpha.alpha0 = alpha;
  o.alpha.adaptive = false;
  SelfGuidedSampler s(kN, o);
  DirectionSet none;
  for (int i = 0; i < kK; ++i) {
    const Eigen::VectorXd g = InitialPoint(500 + i, kN);
    SamplerFeedback fb;
    fb.iteration = i;
    fb.directions = &none;
    fb.estimate = &g;
    s.Observe(fb);
  }
  EXPECT_TRUE(s.subspace_active());
  return s;
}

// Draws `batches` batches of 50 directions (scaled) as columns.
Eigen::MatrixXd Draw(SelfGuidedSampler& s, const NoiseTable& table, Normalization norm, int batches,
                     std::vector<Origin>* origins) {
  Eigen::MatrixXd out(kN, 50 * batches);
  for (int b = 0; b < batches; ++b) {
    const DirectionSet set = testing::DrawSet(s, table, static_cast<std::uint64_t>(b), 50, norm);
    for (int i = 0; i < set.size(); ++i) {
      out.col(50 * b + i) = set.scale[i] * set.Raw(i, kN);
      origins->push_back(set.origin[i]);
    }
  }
  return out;
}

class SamplerMoments : public ::testing::TestWithParam<std::tuple<Exploration, Normalization>> {};

// The empirical second moment E[eps eps^T] over 40000 draws matches the closed form of the chosen options:
// Sigma = alpha (n/k) U U^T + (1 - alpha) I (full space) or + (1 - alpha) n/(n-k) (I - U U^T) (complement),
// the same for both normalisations. Each entry must lie within 5 of its own standard errors (estimated
// from the draws); with 100 entries a false failure has probability below 1e-4.
TEST_P(SamplerMoments, SecondMomentMatchesClosedForm) {
  const auto [exploration, norm] = GetParam();
  const double alpha = 0.4;
  SelfGuidedSampler s = ReadySampler(exploration, alpha);
  const NoiseTable table(17, std::int64_t{1} << 22);
  std::vector<Origin> origins;
  const Eigen::MatrixXd eps = Draw(s, table, norm, 800, &origins);
  const int m = static_cast<int>(eps.cols());
  const Eigen::MatrixXd u = s.archive().Basis();
  const Eigen::MatrixXd p = u * u.transpose();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(kN, kN);
  Eigen::MatrixXd sigma = alpha * (double(kN) / kK) * p;
  sigma += exploration == Exploration::kFullSpace
               ? Eigen::MatrixXd((1 - alpha) * eye)
               : Eigen::MatrixXd((1 - alpha) * kN / double(kN - kK) * (eye - p));
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const Eigen::ArrayXd prod = eps.row(i).array() * eps.row(j).array();
      const double mean = prod.mean();
      const double se = std::sqrt((prod - mean).square().sum() / (m - 1) / m);
      EXPECT_NEAR(mean, sigma(i, j), 5 * se) << "entry " << i << "," << j;
    }
  }
  if (norm == Normalization::kExactNorm) {
    for (int c = 0; c < m; ++c) ASSERT_NEAR(eps.col(c).squaredNorm(), kN, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllOptions, SamplerMoments,
    ::testing::Combine(::testing::Values(Exploration::kFullSpace, Exploration::kComplement),
                       ::testing::Values(Normalization::kGaussian, Normalization::kExactNorm)));

TEST(SelfGuidedSampler, SubspaceDrawsLieInSpanAndComplementDrawsAreOrthogonal) {
  SelfGuidedSampler s = ReadySampler(Exploration::kComplement, 0.5);
  const NoiseTable table(5, std::int64_t{1} << 20);
  std::vector<Origin> origins;
  const Eigen::MatrixXd eps = Draw(s, table, Normalization::kGaussian, 20, &origins);
  const Eigen::MatrixXd u = s.archive().Basis();
  int subspace = 0, complement = 0;
  for (int c = 0; c < eps.cols(); ++c) {
    const Eigen::VectorXd e = eps.col(c);
    if (origins[c] == Origin::kSubspace) {
      ++subspace;
      EXPECT_LT((e - u * (u.transpose() * e)).norm(), 1e-10 * e.norm());
    } else {
      ASSERT_EQ(origins[c], Origin::kComplement);
      ++complement;
      EXPECT_LT((u.transpose() * e).norm(), 1e-10 * e.norm());
    }
  }
  EXPECT_GT(subspace, 0);
  EXPECT_GT(complement, 0);
}

TEST(SelfGuidedSampler, DrawsFromTheSubspaceWithProbabilityAlpha) {
  // 20000 Bernoulli(0.3) coin flips: standard error 3.2e-3; the bound is 5 of them.
  SelfGuidedSampler s = ReadySampler(Exploration::kFullSpace, 0.3);
  const NoiseTable table(5, std::int64_t{1} << 20);
  std::vector<Origin> origins;
  Draw(s, table, Normalization::kGaussian, 400, &origins);
  double sub = 0;
  for (Origin o : origins) sub += o == Origin::kSubspace;
  EXPECT_NEAR(sub / origins.size(), 0.3, 5 * std::sqrt(0.3 * 0.7 / origins.size()));
}

TEST(SelfGuidedSampler, WarmupDrawsOnlyFullSpace) {
  SelfGuidedOptions o;
  o.subspace_dim = 2;
  o.warmup = 5;
  SelfGuidedSampler s(kN, o);
  const NoiseTable table(5, NoiseTable::kBlockSize);
  DirectionSet none;
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd g = InitialPoint(i, kN);
    SamplerFeedback fb;
    fb.directions = &none;
    fb.estimate = &g;
    s.Observe(fb);
  }
  EXPECT_FALSE(s.subspace_active());  // 4 < Tw = 5
  DirectionSet set;
  SampleRequest req;
  req.count = 30;
  req.table = &table;
  s.Sample(req, &set);
  for (Origin origin : set.origin) EXPECT_EQ(origin, Origin::kFullSpace);
  EXPECT_DOUBLE_EQ(s.alpha(), o.alpha.alpha0);  // no alpha updates during the warm-up
}

TEST(SelfGuidedSampler, SameRequestSameDirections) {
  SelfGuidedSampler a = ReadySampler(Exploration::kFullSpace, 0.5);
  SelfGuidedSampler b = ReadySampler(Exploration::kFullSpace, 0.5);
  const NoiseTable table(5, NoiseTable::kBlockSize);
  std::vector<Origin> oa, ob;
  EXPECT_EQ(Draw(a, table, Normalization::kGaussian, 3, &oa),
            Draw(b, table, Normalization::kGaussian, 3, &ob));
}

TEST(SelfGuidedSampler, InvalidOptionsThrowNamingTheField) {
  auto message = [](SelfGuidedOptions o, int n) {
    return testing::InvalidArgumentMessage([&] { SelfGuidedSampler s(n, o); });
  };
  SelfGuidedOptions o;
  o.subspace_dim = 0;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: subspace_dim = 0 must be >= 1");
  o = {};
  EXPECT_EQ(message(o, 20), "SelfGuidedOptions: subspace_dim = 20 must be < the dimension n = 20");
  o = {};
  o.warmup = 5;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: warmup = 5 must be >= subspace_dim = 20");
  o = {};
  o.alpha.alpha_min = 0.9;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: alpha.alpha_min = 0.9 must be <= alpha_max = 0.7");
  o = {};
  o.alpha.delta = 0.99;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: alpha.delta = 0.99 must be a finite number > 1");
}

// An exploration cast in from an integer would draw full-space directions while ToString named it complement.
TEST(SelfGuidedSampler, ExplorationOutsideTheEnumIsRefusedNamingTheValue) {
  SelfGuidedOptions o;
  o.exploration = static_cast<Exploration>(2);
  Refusal why;
  EXPECT_FALSE(o.IsValid(100, &why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "exploration", "2", "is not an Exploration (full or complement)",
                                   "exploration"));
  try {
    SelfGuidedSampler s(100, o);
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.type(), "SelfGuidedOptions");
    EXPECT_EQ(e.field(), "exploration");
    EXPECT_EQ(e.value(), "2");
  }
  o.exploration = Exploration::kComplement;
  EXPECT_TRUE(o.IsValid(100, &why));
}

// An exploration cast in from an integer was named complement, which parses as valid; it is now named as
// invalid.
TEST(SelfGuidedSampler, ToStringNamesAnExplorationOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<Exploration>(2)), "invalid Exploration (2)");
  EXPECT_THROW(ExplorationFromString(ToString(static_cast<Exploration>(2))), std::invalid_argument);
  for (Exploration e : {Exploration::kFullSpace, Exploration::kComplement}) {
    EXPECT_EQ(ExplorationFromString(ToString(e)), e);
  }
}

// Observes estimate g after an iteration whose directions were set, with best min(f+, f-) per direction.
void Feed(SelfGuidedSampler& s, const Eigen::VectorXd& g, const DirectionSet& set,
          const std::vector<double>& best) {
  SamplerFeedback fb;
  fb.directions = &set;
  fb.best_of_pair = best;
  fb.estimate = &g;
  s.Observe(fb);
}

using testing::DrawSet;

// Residual of v after projection on the span of the columns of a, relative to |v|.
double OutOfSpan(const Eigen::MatrixXd& a, const Eigen::VectorXd& v) {
  const Eigen::MatrixXd q = a.householderQr().householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  return (v - q * (q.transpose() * v)).norm() / v.norm();
}

SelfGuidedOptions LagOptions() {
  SelfGuidedOptions o;
  o.subspace_dim = 2;
  o.warmup = 2;
  o.alpha = AlphaRuleOptions{0.5, 1.05, 0.8, 0.1, true};
  o.feedback_lag = true;
  return o;
}

// With the lag, iteration Tw + 1 draws only full-space directions and leaves alpha as it was (without it,
// the same history draws subspace directions, and an empty subspace group would move alpha); from Tw + 2 on,
// iteration t draws from the span of the estimates up to t - 2.
TEST(SelfGuidedSampler, FeedbackLagDrawsFromTheStateOfOneIterationEarlier) {
  const NoiseTable table(5, std::int64_t{1} << 16);
  SelfGuidedSampler lag(kN, LagOptions());
  SelfGuidedOptions plain_options = LagOptions();
  plain_options.feedback_lag = false;
  SelfGuidedSampler plain(kN, plain_options);
  const Eigen::VectorXd g1 = InitialPoint(1, kN), g2 = InitialPoint(2, kN), g3 = InitialPoint(3, kN);
  for (const Eigen::VectorXd* g : {&g1, &g2}) {
    const DirectionSet set = DrawSet(lag, table, 0, 4);
    Feed(lag, *g, set, {1, 2, 3, 4});
    Feed(plain, *g, set, {1, 2, 3, 4});
  }
  EXPECT_TRUE(lag.subspace_active());
  EXPECT_FALSE(lag.drawing_from_subspace());
  EXPECT_TRUE(plain.drawing_from_subspace());
  const DirectionSet third = DrawSet(lag, table, 2, 40);
  for (Origin origin : third.origin) EXPECT_EQ(origin, Origin::kFullSpace);
  int plain_subspace = 0;
  for (Origin origin : DrawSet(plain, table, 2, 40).origin) plain_subspace += origin == Origin::kSubspace;
  EXPECT_GT(plain_subspace, 0);
  Feed(lag, g3, third, std::vector<double>(40, 1.0));
  EXPECT_EQ(lag.alpha(), 0.5);  // all directions were full-space ones: no update
  ASSERT_TRUE(lag.drawing_from_subspace());
  const DirectionSet fourth = DrawSet(lag, table, 3, 60);
  Eigen::MatrixXd old_span(kN, 2), new_span(kN, 2);
  old_span << g1, g2;
  new_span << g2, g3;  // the latest archive (k = 2)
  int subspace = 0;
  double worst_new = 0.0;
  for (int i = 0; i < fourth.size(); ++i) {
    if (fourth.origin[i] != Origin::kSubspace) continue;
    ++subspace;
    const Eigen::VectorXd d = fourth.scale[i] * fourth.Raw(i, kN);
    EXPECT_LT(OutOfSpan(old_span, d), 1e-10);
    worst_new = std::max(worst_new, OutOfSpan(new_span, d));
  }
  EXPECT_GT(subspace, 0);
  EXPECT_GT(worst_new, 1e-3);  // not drawn from the latest archive
}

// The lagged half of the state is saved: a loaded sampler draws what the original draws, and a lagged count
// that is not one below the latest is refused.
TEST(SelfGuidedSampler, FeedbackLagStateRoundTrips) {
  const NoiseTable table(5, std::int64_t{1} << 16);
  SelfGuidedSampler a(kN, LagOptions());
  for (int t = 0; t < 5; ++t) {
    const DirectionSet set = DrawSet(a, table, t, 6);
    Feed(a, InitialPoint(10 + t, kN), set, {6, 1, 5, 2, 4, 3});
  }
  nlohmann::json state;
  a.SaveState(&state);
  ASSERT_TRUE(state.contains("lagged"));
  EXPECT_EQ(state["lagged"]["observed"], 4);
  SelfGuidedSampler b(kN, LagOptions());
  b.LoadState(state);
  const DirectionSet da = DrawSet(a, table, 9, 12), db = DrawSet(b, table, 9, 12);
  ASSERT_EQ(da.size(), db.size());
  for (int i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da.origin[i], db.origin[i]);
    EXPECT_EQ(da.scale[i] * da.Raw(i, kN), db.scale[i] * db.Raw(i, kN));
  }
  state["lagged"]["observed"] = 2;
  SelfGuidedSampler c(kN, LagOptions());
  try {
    c.LoadState(state);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "SelfGuidedSampler: saved lagged observed = 2 must be one below observed = 5");
  }
}

SelfGuidedOptions BlendOptions(double alpha0, double alpha_min) {
  SelfGuidedOptions o;
  o.subspace_dim = kK;
  o.warmup = kK;
  o.mixing = Mixing::kBlend;
  o.alpha = AlphaRuleOptions{alpha0, 1.05, 0.8, alpha_min, true};
  return o;
}

// Each blended direction is alpha u/|u| + (1 - alpha) v/|v|, with v its table slice and u in the span of
// the archive, scaled to norm sqrt(n) whatever the request's normalisation.
TEST(SelfGuidedSampler, BlendMixesAUnitSubspaceAndAUnitFullSpaceDirection) {
  const NoiseTable table(5, std::int64_t{1} << 16);
  SelfGuidedSampler s(kN, BlendOptions(0.3, 0.1));
  Eigen::MatrixXd span(kN, kK);
  for (int t = 0; t < kK; ++t) {
    span.col(t) = InitialPoint(20 + t, kN);
    Feed(s, span.col(t), DrawSet(s, table, t, 3), {1, 2, 3});
  }
  ASSERT_TRUE(s.drawing_from_subspace());
  const double alpha = s.alpha();
  SampleRequest req;
  req.seed = 3;
  req.stream = 7;
  req.count = 20;
  req.table = &table;
  DirectionSet set;
  s.Sample(req, &set);
  const TableSlices slices(req, kN);
  ASSERT_EQ(set.size(), 20);
  for (int i = 0; i < set.size(); ++i) {
    EXPECT_EQ(set.origin[i], Origin::kSubspace);
    const Eigen::VectorXd raw = set.Raw(i, kN);
    EXPECT_NEAR((set.scale[i] * raw).norm(), std::sqrt(double(kN)), 1e-12);
    const Eigen::Map<const Eigen::VectorXd> v(slices(static_cast<std::uint64_t>(i)), kN);
    const Eigen::VectorXd u = raw - (1.0 - alpha) / v.norm() * v;  // alpha u/|u|
    EXPECT_NEAR(u.norm(), alpha, 1e-12);
    EXPECT_LT(OutOfSpan(span, u), 1e-10);
  }
}

// alpha rises when an iteration's best value beats the previous iteration's and falls otherwise; below
// alpha = 0.01 the directions are plain full-space ones.
TEST(SelfGuidedSampler, BlendMovesAlphaWithTheBestValueAndFallsBackBelowOnePercent) {
  const NoiseTable table(5, std::int64_t{1} << 16);
  SelfGuidedSampler s(kN, BlendOptions(0.5, 0.005));
  for (int t = 0; t < kK; ++t) Feed(s, InitialPoint(30 + t, kN), DrawSet(s, table, t, 3), {5, 4, 6});
  EXPECT_EQ(s.alpha(), 0.5);                                          // no updates in the warm-up
  Feed(s, InitialPoint(40, kN), DrawSet(s, table, 2, 3), {7, 3, 9});  // best 3 < 4
  EXPECT_EQ(s.alpha(), 0.5 * 1.05);
  Feed(s, InitialPoint(41, kN), DrawSet(s, table, 3, 3), {3.5, 8, 9});  // best 3.5 > 3
  EXPECT_EQ(s.alpha(), 0.5 * 1.05 / 1.05);
  nlohmann::json state;
  s.SaveState(&state);
  EXPECT_EQ(state["previous_best"], 3.5);
  // Drive alpha below 0.01 with iterations that never improve.
  for (int t = 0; t < 100; ++t) Feed(s, InitialPoint(50 + t, kN), DrawSet(s, table, 4 + t, 3), {10, 10, 10});
  ASSERT_LT(s.alpha(), 0.01);
  for (Origin origin : DrawSet(s, table, 200, 10).origin) EXPECT_EQ(origin, Origin::kFullSpace);
}

TEST(SelfGuidedSampler, BlendNeedsFullSpaceExplorationAndNamesParse) {
  SelfGuidedOptions o = BlendOptions(0.5, 0.1);
  o.exploration = Exploration::kComplement;
  Refusal why;
  EXPECT_FALSE(o.IsValid(kN, &why));
  EXPECT_TRUE(
      sges_test::IsRefusal(why, "exploration", "complement",
                           "must be full with mixing = blend (it takes its other part from the full space)"));
  o = BlendOptions(0.5, 0.1);
  o.mixing = static_cast<Mixing>(4);
  EXPECT_FALSE(o.IsValid(kN, &why));
  EXPECT_TRUE(sges_test::IsRefusal(why, "mixing", "4", "is not a Mixing (choose or blend)"));
  for (Mixing m : {Mixing::kChoose, Mixing::kBlend}) EXPECT_EQ(MixingFromString(ToString(m)), m);
  EXPECT_THROW(MixingFromString("mix"), std::invalid_argument);
}

}  // namespace
}  // namespace sges
