#include "sges/es/direction_sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "es/es_test_util.h"
#include "sges/es/asebo_sampler.h"
#include "sges/es/guided_sampler.h"
#include "sges/es/isotropic_sampler.h"
#include "sges/es/self_guided_sampler.h"

namespace sges {
namespace {

SampleRequest Request(const NoiseTable& table, std::uint64_t iteration,
                      RngDomain domain = RngDomain::kDirection) {
  SampleRequest r;
  r.seed = 7;
  r.domain = domain;
  r.stream = iteration;
  r.table = &table;
  return r;
}

TEST(TableSlices, ConsecutiveIndicesTakeConsecutiveDisjointSlices) {
  const NoiseTable table(7, 1 << 16);
  const int n = 100;
  const TableSlices slices(Request(table, 3), n);
  const std::int64_t span = table.size() - n + 1;
  for (std::uint64_t i = 0; i + 1 < 50; ++i) {
    const std::int64_t a = slices.offset(i), b = slices.offset(i + 1);
    ASSERT_GE(a, 0);
    ASSERT_LT(a, span);
    // Either the next slice starts where this one ends, or the run wrapped around the table's end.
    if (b != a + n) {
      EXPECT_EQ(b, (a + n) % span) << "index " << i;
    }
  }
}

TEST(TableSlices, OffsetsAreAPureFunctionOfTheKey) {
  const NoiseTable table(7, 1 << 16);
  const TableSlices a(Request(table, 5), 64), b(Request(table, 5), 64);
  for (std::uint64_t i : {0ull, 1ull, 17ull, 1000ull}) EXPECT_EQ(a.offset(i), b.offset(i));
  EXPECT_EQ(a(3), table.data(a.offset(3)));
}

TEST(TableSlices, IterationsAndDomainsStartAtIndependentPlaces) {
  const NoiseTable table(7, 1 << 20);
  std::set<std::int64_t> starts;
  for (std::uint64_t t = 0; t < 200; ++t) starts.insert(TableSlices(Request(table, t), 1000).offset(0));
  // 200 uniform draws from ~1e6 starts collide with probability ~2%; a repeated base would collide always.
  EXPECT_GE(starts.size(), 199u);
  EXPECT_NE(TableSlices(Request(table, 4, RngDomain::kDirection), 1000).offset(0),
            TableSlices(Request(table, 4, RngDomain::kVariance), 1000).offset(0));
}

TEST(TableSlices, StartsAreUniformOverTheTable) {
  // Chi-square over 16 bins of 4000 bases: the 0.999 quantile for 15 degrees of freedom is 37.7.
  const NoiseTable table(7, 1 << 16);
  const int n = 256, draws = 4000, bins = 16;
  const double span = static_cast<double>(table.size() - n + 1);
  std::vector<int> count(bins, 0);
  for (int t = 0; t < draws; ++t) {
    const auto o = TableSlices(Request(table, static_cast<std::uint64_t>(t)), n).offset(0);
    ++count[std::min(bins - 1, static_cast<int>(o / span * bins))];
  }
  double chi2 = 0.0;
  for (int c : count)
    chi2 += (c - draws / double(bins)) * (c - draws / double(bins)) / (draws / double(bins));
  EXPECT_LT(chi2, 37.7);
}

TEST(TableSlices, AWholeTableLongRunWrapsInRange) {
  const NoiseTable table(7, 1000);
  const int n = 300;
  const TableSlices slices(Request(table, 1), n);
  for (std::uint64_t i = 0; i < 20; ++i) {
    EXPECT_GE(slices.offset(i), 0);
    EXPECT_LE(slices.offset(i) + n, table.size());
  }
}

using testing::ExpectRefused;

TEST(SampleRequest, IsValidNamesTheFieldAndValue) {
  const NoiseTable table(7, NoiseTable::kBlockSize);
  const int size = static_cast<int>(table.size());
  SampleRequest r = Request(table, 0);
  std::string why;
  EXPECT_TRUE(r.IsValid(size, &why));
  EXPECT_FALSE(r.IsValid(size + 1, &why));
  EXPECT_EQ(why, "table has 65536 entries, fewer than the dimension n = 65537");
  r.count = -1;
  EXPECT_FALSE(r.IsValid(10, &why));
  EXPECT_EQ(why, "count = -1 must be >= 0");
  r.count = 0;
  r.normalization = static_cast<Normalization>(7);
  EXPECT_FALSE(r.IsValid(10, &why));
  EXPECT_EQ(why, "normalization = 7 is not a Normalization (gaussian or exact-norm)");
  r.normalization = Normalization::kExactNorm;
  r.table = nullptr;
  EXPECT_FALSE(r.IsValid(10, &why));
  EXPECT_EQ(why, "table is null");
}

// A sampler of the user's may pass a request of its own to the library's samplers and helpers (as ASEBO's
// fixed norm does): a normalization cast in from an integer was scaled as a Gaussian one without a word.
TEST(SampleRequest, EveryLibrarySamplerAndHelperRefusesANormalizationOutsideTheEnum) {
  const int n = 30;  // above the default subspace_dim of 20
  const NoiseTable table(7, 1 << 16);
  SampleRequest r = Request(table, 0);
  r.count = 4;
  r.normalization = static_cast<Normalization>(7);
  const std::string expected =
      "SampleRequest: normalization = 7 is not a Normalization (gaussian or exact-norm)";
  DirectionSet set;
  ExpectRefused([&] { AppendFullSpaceDirection(table.data(), r, n, &set); }, expected);
  ExpectRefused([&] { AppendFullSpaceDirections(r, TableSlices(r, n), n, &set); }, expected);
  EXPECT_EQ(set.size(), 0);
  std::vector<std::unique_ptr<DirectionSampler>> samplers;
  samplers.push_back(std::make_unique<IsotropicSampler>(n));
  samplers.push_back(std::make_unique<SelfGuidedSampler>(n, SelfGuidedOptions{}));
  samplers.push_back(std::make_unique<GuidedSampler>(n, GuidedOptions{}));
  samplers.push_back(std::make_unique<AseboSampler>(n, AseboSamplerOptions{}));
  for (const auto& sampler : samplers) {
    SCOPED_TRACE(sampler->name());
    ExpectRefused([&] { sampler->Sample(r, &set); }, expected);
    EXPECT_EQ(set.size(), 0);
    SampleRequest negative = Request(table, 0);
    negative.count = -2;
    ExpectRefused([&] { sampler->Sample(negative, &set); }, "SampleRequest: count = -2 must be >= 0");
    SampleRequest no_table = Request(table, 0);
    no_table.table = nullptr;
    ExpectRefused([&] { sampler->Sample(no_table, &set); }, "SampleRequest: table is null");
  }
}

TEST(TableSlices, RefusesSlicesTheTableCannotHold) {
  const NoiseTable table(7, NoiseTable::kBlockSize);
  SampleRequest r = Request(table, 0);
  ExpectRefused([&] { TableSlices(r, 65537); },
                "TableSlices: slices of n = 65537 entries do not fit a table of 65536");
  ExpectRefused([&] { TableSlices(r, 0); },
                "TableSlices: slices of n = 0 entries do not fit a table of 65536");
  EXPECT_NO_THROW(TableSlices(r, 65536));
  r.table = nullptr;
  ExpectRefused([&] { TableSlices(r, 10); }, "TableSlices: the request's table is null");
}

}  // namespace
}  // namespace sges
