#include "sges/es/self_guided_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <tuple>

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
    DirectionSet set;
    SampleRequest req;
    req.seed = 3;
    req.stream = static_cast<std::uint64_t>(b);
    req.count = 50;
    req.table = &table;
    req.normalization = norm;
    s.Sample(req, &set);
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
  for (Origin origin : set.origin) EXPECT_EQ(origin, Origin::kFull);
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
    try {
      SelfGuidedSampler s(n, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SelfGuidedOptions o;
  o.subspace_dim = 0;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: subspace_dim (k) = 0 must be >= 1");
  o = {};
  EXPECT_EQ(message(o, 20), "SelfGuidedOptions: subspace_dim (k) = 20 must be < the dimension n = 20");
  o = {};
  o.warmup = 5;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: warmup (Tw) = 5 must be >= subspace_dim (k) = 20");
  o = {};
  o.alpha.alpha_min = 0.9;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: alpha_min (0.9) must be <= alpha_max (0.7)");
  o = {};
  o.alpha.delta = 0.99;
  EXPECT_EQ(message(o, 100), "SelfGuidedOptions: delta = 0.99 must be > 1");
}

// An exploration cast in from an integer would draw full-space directions while ToString named it complement.
TEST(SelfGuidedSampler, ExplorationOutsideTheEnumIsRefusedNamingTheValue) {
  SelfGuidedOptions o;
  o.exploration = static_cast<Exploration>(2);
  std::string why;
  EXPECT_FALSE(o.IsValid(100, &why));
  EXPECT_EQ(why, "exploration = 2 is not an Exploration (full or complement)");
  try {
    SelfGuidedSampler s(100, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "SelfGuidedOptions: exploration = 2 is not an Exploration (full or complement)");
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

}  // namespace
}  // namespace sges
