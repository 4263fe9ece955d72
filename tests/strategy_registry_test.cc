// Tests of the strategy registry: every algorithm builds by name with the paper's defaults for n, records
// the options it was built with, and gets a noise table exactly when its family draws from one.
#include "sges/strategy_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "sges/core/noise_table.h"
#include "sges/core/option_error.h"
#include "sges/es/gradient_es.h"

namespace sges {
namespace {

StrategySettings Settings(const std::string& algo, int n, std::map<std::string, OptionValue> values = {}) {
  return StrategySettings{algo, 7, n, std::move(values)};
}

TEST(StrategyRegistry, EveryAlgorithmBuildsByNameAndRecordsEveryOptionItsDescriptionHas) {
  std::set<std::string> names;
  for (const AlgorithmEntry& e : Algorithms()) {
    SCOPED_TRACE(e.name);
    EXPECT_TRUE(names.insert(e.name).second) << "a name registered twice";
    EXPECT_EQ(&FindAlgorithm(e.name), &e);
    const StrategySettings s = Settings(e.name, 40);
    nlohmann::json recorded;
    auto strategy = MakeStrategy(s, Eigen::VectorXd::Zero(40), MakeNoiseTable(s), &recorded);
    ASSERT_NE(strategy, nullptr);
    EXPECT_EQ(strategy->dimension(), 40);
    EXPECT_EQ(recorded.at("algo"), e.name);
    for (const OptionField& f : e.fields) EXPECT_TRUE(recorded.contains(f.key)) << f.key;
    EXPECT_NE(AlgorithmNames().find(e.name), std::string::npos);
  }
  EXPECT_EQ(names, (std::set<std::string>{"es", "sges", "ges", "asebo", "cmaes", "sep-cmaes"}));
}

TEST(StrategyRegistry, KeysNotGivenTakeThePapersBlackBoxDefaultsForN) {
  const int n = 400;
  for (const char* algo : {"es", "sges", "ges", "asebo"}) {
    SCOPED_TRACE(algo);
    const StrategySettings s = Settings(algo, n);
    nlohmann::json recorded;
    MakeStrategy(s, Eigen::VectorXd::Zero(n), MakeNoiseTable(s), &recorded);
    EXPECT_DOUBLE_EQ(recorded.at("sigma").get<double>(), 0.01 / std::sqrt(400.0));
    EXPECT_DOUBLE_EQ(recorded.at("lr").get<double>(), 0.5 / 400);
    if (recorded.contains("warmup")) {
      EXPECT_EQ(recorded.at("warmup"), recorded.at("k"));
    }
  }
  for (const char* algo : {"cmaes", "sep-cmaes"}) {
    SCOPED_TRACE(algo);
    nlohmann::json recorded;
    MakeStrategy(Settings(algo, n, {{"pop", std::int64_t{30}}}), Eigen::VectorXd::Zero(n), nullptr,
                 &recorded);
    EXPECT_EQ(recorded.at("lambda"), 60);  // 2 * pop: P pairs are 2P evaluations
    EXPECT_DOUBLE_EQ(recorded.at("sigma").get<double>(), 0.01 / std::sqrt(400.0));  // sigma0
  }
  // A value given wins over the default for n, and warmup is k only while not given.
  nlohmann::json recorded;
  MakeStrategy(Settings("sges", n, {{"lr", 0.25}, {"k", std::int64_t{7}}, {"warmup", std::int64_t{9}}}),
               Eigen::VectorXd::Zero(n), nullptr, &recorded);
  EXPECT_EQ(recorded.at("lr"), 0.25);
  EXPECT_EQ(recorded.at("k"), 7);
  EXPECT_EQ(recorded.at("warmup"), 9);
}

TEST(StrategyRegistry, OnlyTheGradientEsFamilyGetsANoiseTableOfTheSizeForN) {
  for (const AlgorithmEntry& e : Algorithms()) {
    SCOPED_TRACE(e.name);
    const auto table = MakeNoiseTable(Settings(e.name, 3000));
    if (e.family == AlgorithmFamily::kCmaes) {
      EXPECT_EQ(table, nullptr);
      continue;
    }
    ASSERT_NE(table, nullptr);
    EXPECT_EQ(table->seed(), 7u);
    EXPECT_EQ(table->size(), NoiseTable::SizeFor(3000));
  }
  EXPECT_EQ(FindAlgorithm("cmaes").family, AlgorithmFamily::kCmaes);
  EXPECT_EQ(FindAlgorithm("sep-cmaes").family, AlgorithmFamily::kCmaes);
  EXPECT_EQ(FindAlgorithm("sges").family, AlgorithmFamily::kGradientEs);
  const auto given = MakeNoiseTable(Settings("es", 10, {{"noise-table", std::int64_t{1} << 16}}));
  ASSERT_NE(given, nullptr);
  EXPECT_EQ(given->size(), std::int64_t{1} << 16);
}

TEST(StrategyRegistry, AnUnknownNameOrARefusedValueIsAnOptionErrorNamingTheFieldAndValue) {
  try {
    MakeStrategy(Settings("sgse", 5), Eigen::VectorXd::Zero(5));
    FAIL() << "built an unknown algorithm";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "algo");
    EXPECT_EQ(e.value(), "sgse");
  }
  try {
    MakeNoiseTable(Settings("sgse", 5));
    FAIL() << "made a table for an unknown algorithm";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "algo");
  }
  try {
    MakeStrategy(Settings("es", 5, {{"sigma", -1.0}}), Eigen::VectorXd::Zero(5));
    FAIL() << "built with sigma = -1";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "sigma");
    EXPECT_EQ(e.value(), "-1");
  }
  try {
    NoiseTableSize(Settings("es", 5, {{"noise-table", std::int64_t{-3}}}));
    FAIL() << "took a table of -3 entries";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "noise-table");
  }
}

}  // namespace
}  // namespace sges
