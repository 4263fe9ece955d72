#include "sges/es/fitness_shaping.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

#include "sges/es/factories.h"

namespace sges {
namespace {

// rank / (N - 1) - 0.5 with rank 0 the lowest: {3, 1, 2, 5} has ranks {2, 0, 1, 3}.
TEST(CenteredRanks, EqualTheirClosedForm) {
  const std::vector<double> values = {3.0, 1.0, 2.0, 5.0};
  std::vector<double> out(4);
  CenteredRanks(values, out);
  EXPECT_EQ(out, (std::vector<double>{2.0 / 3 - 0.5, -0.5, 1.0 / 3 - 0.5, 0.5}));
  // Equal values are ranked by position; one value is 0; the sizes must agree.
  const std::vector<double> ties = {7.0, 7.0, -1.0};
  std::vector<double> tied(3);
  CenteredRanks(ties, tied);
  EXPECT_EQ(tied, (std::vector<double>{0.0, 0.5, -0.5}));
  std::vector<double> one(1, 9.0);
  CenteredRanks(std::vector<double>{42.0}, one);
  EXPECT_EQ(one[0], 0.0);
  EXPECT_THROW(CenteredRanks(values, one), std::invalid_argument);
}

TEST(FitnessShaping, NamesParse) {
  for (const auto& [value, name] : FitnessShapingNames()) {
    EXPECT_EQ(ToString(value), name);
    EXPECT_EQ(FitnessShapingFromString(name), value);
  }
  EXPECT_THROW(FitnessShapingFromString("ranks"), std::invalid_argument);
}

// Returns the iterates of 20 Vanilla ES iterations on f, from the same start and seed.
std::vector<Eigen::VectorXd> Iterates(FitnessShaping shaping, double scale, double shift) {
  VanillaEsOptions o;
  o.es.seed = 3;
  o.es.num_directions = 6;
  o.es.sigma = 0.1;
  o.es.noise_table_size = 1 << 16;
  o.es.fitness_shaping = shaping;
  o.step.learning_rate = 0.05;
  auto es = MakeVanillaEs(Eigen::VectorXd::Constant(8, 1.0), o);
  std::vector<Eigen::VectorXd> xs;
  for (int t = 0; t < 20; ++t) {
    const CandidateBatch& batch = es->Ask();
    std::vector<double> values;
    Eigen::VectorXd x(8);
    for (int i = 0; i < batch.size(); ++i) {
      batch.Point(i, x);
      values.push_back(scale * x.squaredNorm() + shift);
    }
    es->Tell(values);
    xs.push_back(es->current());
  }
  return xs;
}

// Ranks see only the order of the values: a run on 3 f + 7 goes exactly as on f, which it does not without.
TEST(FitnessShaping, CenteredRanksMakeTheRunInvariantToAnIncreasingTransform) {
  EXPECT_EQ(Iterates(FitnessShaping::kCenteredRanks, 1.0, 0.0),
            Iterates(FitnessShaping::kCenteredRanks, 3.0, 7.0));
  EXPECT_NE(Iterates(FitnessShaping::kNone, 1.0, 0.0), Iterates(FitnessShaping::kNone, 3.0, 7.0));
  EXPECT_NE(Iterates(FitnessShaping::kNone, 1.0, 0.0), Iterates(FitnessShaping::kCenteredRanks, 1.0, 0.0));
}

}  // namespace
}  // namespace sges
