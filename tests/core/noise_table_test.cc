#include "sges/core/noise_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sges {
namespace {

TEST(NoiseTable, ThreadCountDoesNotChangeTheTable) {
  const NoiseTable one(42, 5 * NoiseTable::kBlockSize + 17, 1);
  const NoiseTable three(42, 5 * NoiseTable::kBlockSize + 17, 3);
  ASSERT_EQ(one.size(), 6 * NoiseTable::kBlockSize);
  ASSERT_EQ(one.size(), three.size());
  for (std::int64_t i = 0; i < one.size(); ++i) ASSERT_EQ(one.data()[i], three.data()[i]) << i;
}

TEST(NoiseTable, SeedsGiveDifferentTables) {
  const NoiseTable a(1, NoiseTable::kBlockSize), b(2, NoiseTable::kBlockSize);
  int same = 0;
  for (std::int64_t i = 0; i < a.size(); ++i) same += a.data()[i] == b.data()[i];
  EXPECT_LT(same, 5);
}

TEST(NoiseTable, EntriesAreStandardNormal) {
  // 2^20 entries: standard errors 1e-3 (mean) and 1.4e-3 (variance); bounds are 5 of them.
  const NoiseTable t(9, std::int64_t{1} << 20);
  double m1 = 0, m2 = 0;
  for (std::int64_t i = 0; i < t.size(); ++i) {
    m1 += t.data()[i];
    m2 += t.data()[i] * t.data()[i];
  }
  m1 /= t.size();
  m2 /= t.size();
  EXPECT_NEAR(m1, 0.0, 5e-3);
  EXPECT_NEAR(m2, 1.0, 7e-3);
}

TEST(NoiseTable, SharedReturnsTheSameTableWhileAlive) {
  auto a = NoiseTable::Shared(77, NoiseTable::kBlockSize);
  auto b = NoiseTable::Shared(77, NoiseTable::kBlockSize);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), NoiseTable::Shared(78, NoiseTable::kBlockSize).get());
}

TEST(NoiseTable, SizeForIsAThousandTimesTheDimensionAsAPowerOfTwoWithinItsBounds) {
  constexpr std::int64_t k = 1;
  EXPECT_EQ(NoiseTable::SizeFor(1), k << 20);     // the floor
  EXPECT_EQ(NoiseTable::SizeFor(1000), k << 20);  // 1,024,000 -> 2^20
  EXPECT_EQ(NoiseTable::SizeFor(1024), k << 20);  // exactly 2^20
  EXPECT_EQ(NoiseTable::SizeFor(1025), k << 21);
  EXPECT_EQ(NoiseTable::SizeFor(6392), k << 23);  // Humanoid-v2's linear policy: 6,545,408 -> 2^23
  EXPECT_EQ(NoiseTable::SizeFor(16384), k << 24);
  EXPECT_EQ(NoiseTable::SizeFor(1 << 22), k << 24);        // the ceiling
  EXPECT_EQ(NoiseTable::SizeFor((1 << 24) + 1), k << 26);  // never below 2 n
}

TEST(NoiseTable, RejectsEmptySize) { EXPECT_THROW(NoiseTable(1, 0), std::invalid_argument); }

}  // namespace
}  // namespace sges
