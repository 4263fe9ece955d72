#include "sges/core/rng.h"

#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <tuple>
#include <vector>

namespace sges {
namespace {

TEST(Rng, SameKeyGivesSameStream) {
  Rng a(7, RngDomain::kDirection, 3, 4), b(7, RngDomain::kDirection, 3, 4);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Normal(), b.Normal());
}

TEST(Rng, EveryKeyPartSeparatesStreams) {
  const std::uint64_t base = Rng(7, RngDomain::kDirection, 3, 4).NextU64();
  EXPECT_NE(base, Rng(8, RngDomain::kDirection, 3, 4).NextU64());
  EXPECT_NE(base, Rng(7, RngDomain::kVariance, 3, 4).NextU64());
  EXPECT_NE(base, Rng(7, RngDomain::kDirection, 4, 4).NextU64());
  EXPECT_NE(base, Rng(7, RngDomain::kDirection, 3, 5).NextU64());
}

TEST(Rng, BulkFillEqualsOneAtATime) {
  Rng a(11, RngDomain::kUser), b(11, RngDomain::kUser);
  std::vector<double> bulk(1000);
  a.FillNormal(bulk);
  for (double v : bulk) ASSERT_EQ(v, b.Normal());
}

// An implementation of Philox4x64-10 written from the Random123 paper (Salmon, Moraes, Dror & Shaw,
// "Parallel random numbers: as easy as 1, 2, 3", SC11), independent of the library's use of Random123.
// One round: (L0, R0, L1, R1) -> (hi(M1 L1) ^ R0 ^ k0, lo(M1 L1), hi(M0 L0) ^ R1 ^ k1, lo(M0 L0)); the
// key is bumped by the Weyl constants between rounds.
using Block = std::array<std::uint64_t, 4>;

Block Philox4x64x10(Block c, std::array<std::uint64_t, 2> k) {
  constexpr std::uint64_t kM0 = 0xD2E7470EE14C6C93, kM1 = 0xCA5A826395121157;
  constexpr std::uint64_t kW0 = 0x9E3779B97F4A7C15, kW1 = 0xBB67AE8584CAA73B;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k[0] += kW0;
      k[1] += kW1;
    }
    const __uint128_t p0 = static_cast<__uint128_t>(kM0) * c[0];
    const __uint128_t p1 = static_cast<__uint128_t>(kM1) * c[2];
    c = {static_cast<std::uint64_t>(p1 >> 64) ^ c[1] ^ k[0], static_cast<std::uint64_t>(p1),
         static_cast<std::uint64_t>(p0 >> 64) ^ c[3] ^ k[1], static_cast<std::uint64_t>(p0)};
  }
  return c;
}

// The philox4x64 10-round known answers of Random123's examples/kat_vectors (counter, key, result).
struct KnownAnswer {
  Block counter;
  std::array<std::uint64_t, 2> key;
  Block result;
};
constexpr std::uint64_t kOnes = ~std::uint64_t{0};
const KnownAnswer kPhilox4x64x10Kat[] = {
    {{0, 0, 0, 0}, {0, 0}, {0x16554d9eca36314c, 0xdb20fe9d672d0fdc, 0xd7e772cee186176b, 0x7e68b68aec7ba23b}},
    {{kOnes, kOnes, kOnes, kOnes},
     {kOnes, kOnes},
     {0x87b092c3013fe90b, 0x438c3c67be8d0224, 0x9cc7d7c69cd777b6, 0xa09caebf594f0ba0}},
    {{0x243f6a8885a308d3, 0x13198a2e03707344, 0xa4093822299f31d0, 0x082efa98ec4e6c89},
     {0x452821e638d01377, 0xbe5466cf34e90c6c},
     {0xa528f45403e61d95, 0x38c72dbd566e9788, 0xa5a1610e72fd18b5, 0x57bd43b5e52b7fe6}},
};

TEST(Rng, ReferencePhiloxMatchesRandom123KnownAnswers) {
  for (const KnownAnswer& kat : kPhilox4x64x10Kat) EXPECT_EQ(Philox4x64x10(kat.counter, kat.key), kat.result);
  // The Random123 header the library uses gives the same answers.
  for (const KnownAnswer& kat : kPhilox4x64x10Kat) {
    r123::Philox4x64 philox;
    const r123::Philox4x64::ctr_type c = {{kat.counter[0], kat.counter[1], kat.counter[2], kat.counter[3]}};
    const r123::Philox4x64::key_type k = {{kat.key[0], kat.key[1]}};
    const r123::Philox4x64::ctr_type r = philox(c, k);
    EXPECT_EQ((Block{r[0], r[1], r[2], r[3]}), kat.result);
  }
}

// The Rng with seed 0, domain 0 and a = b = 0 is Philox4x64-10 at key (0, 0) from counter (0, 0, 0, 0):
// its first four numbers are the published all-zero answer.
TEST(Rng, FirstBlockOfTheZeroStreamIsTheKnownAnswer) {
  Rng r(0, static_cast<RngDomain>(0), 0, 0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.NextU64(), kPhilox4x64x10Kat[0].result[i]) << i;
}

// The stream documented in rng.h, from the reference Philox: key (seed, domain), counter (a, b, block, 0),
// each block's four numbers in order.
class ReferenceStream {
 public:
  ReferenceStream(std::uint64_t seed, RngDomain domain, std::uint64_t a, std::uint64_t b)
      : key_{seed, static_cast<std::uint64_t>(domain)}, a_(a), b_(b) {}
  std::uint64_t Next() {
    if (pos_ == 4) {
      block_ = Philox4x64x10({a_, b_, counter_++, 0}, key_);
      pos_ = 0;
    }
    return block_[pos_++];
  }

 private:
  std::array<std::uint64_t, 2> key_;
  std::uint64_t a_, b_, counter_ = 0;
  Block block_{};
  int pos_ = 4;
};

// Every part of the key and the counter lands where rng.h says, over 100 blocks (past the bulk refill of
// 16 blocks), for keys with all bits in use.
TEST(Rng, StreamIsPhiloxOfSeedDomainAndCounters) {
  const std::uint64_t big = 0xfedcba9876543210;
  for (const auto& [seed, domain, a, b] :
       {std::tuple<std::uint64_t, RngDomain, std::uint64_t, std::uint64_t>{2016, RngDomain::kDirection, 3, 4},
        {big, RngDomain::kUser, ~big, kOnes},
        {1, RngDomain::kNoiseTable, kOnes, 0}}) {
    Rng r(seed, domain, a, b);
    ReferenceStream ref(seed, domain, a, b);
    for (int i = 0; i < 400; ++i) ASSERT_EQ(r.NextU64(), ref.Next()) << seed << " " << i;
    Rng u(seed, domain, a, b);
    ReferenceStream ru(seed, domain, a, b);
    for (int i = 0; i < 400; ++i) ASSERT_EQ(u.Uniform(), static_cast<double>(ru.Next() >> 11) * 0x1.0p-53);
  }
}

// The normal transform, written here from the ziggurat's definition (Marsaglia & Tsang, "The ziggurat
// method for generating random variables", J. Stat. Softw. 2000, with Doornik's 2005 formulation that rng.cc
// names): 128 layers of equal area v under f(x) = exp(-x^2 / 2), the base layer holding the tail beyond r.
// Layer boundaries: x[1] = r, f(x[i + 1]) = f(x[i]) + v / x[i], x[128] = 0, and x[0] = v / f(r) gives the
// base layer the width of a rectangle of area v. From one 64-bit number: the layer is its low 7 bits and
// u = (top 53 bits + 1/2) 2^-52 - 1, uniform on (-1, 1) (the layout rng.cc documents); x = u x[i] is
// returned if |x| < x[i + 1]; else layer 0 draws from the tail by Marsaglia's method and others accept x
// if a uniform height under the wedge falls below f(x).
class ReferenceNormal {
 public:
  // Marsaglia & Tsang's constants for 128 layers.
  static constexpr double kR = 3.442619855899;
  static constexpr double kV = 9.91256303526217e-3;

  ReferenceNormal() {
    x_[0] = kV / F(kR);
    x_[1] = kR;
    for (int i = 2; i < 128; ++i) x_[i] = std::sqrt(-2.0 * std::log(F(x_[i - 1]) + kV / x_[i - 1]));
    x_[128] = 0.0;
  }
  static double F(double x) { return std::exp(-0.5 * x * x); }
  double x(int i) const { return x_[i]; }

  // Returns a normal deviate from stream s and counts which way it was made.
  double Draw(ReferenceStream& s) {
    for (;;) {
      const std::uint64_t bits = s.Next();
      const int i = static_cast<int>(bits % 128);
      const double u = (static_cast<double>(bits >> 11) + 0.5) / 0x1.0p52 - 1.0;
      const double x = u * x_[i];
      if (std::fabs(x) < x_[i + 1]) {
        ++inside;
        return x;
      }
      if (i == 0) {
        ++tail;
        double t, y;
        do {
          t = -std::log(1.0 - Uniform(s)) / kR;
          y = -std::log(1.0 - Uniform(s));
        } while (2.0 * y < t * t);
        return u < 0 ? -(kR + t) : kR + t;
      }
      ++wedge;
      if (F(x_[i + 1]) + Uniform(s) * (F(x_[i]) - F(x_[i + 1])) < F(x)) return x;
    }
  }
  int inside = 0, wedge = 0, tail = 0;

 private:
  static double Uniform(ReferenceStream& s) { return static_cast<double>(s.Next() >> 11) * 0x1.0p-53; }
  std::array<double, 129> x_;
};

// The published constants are those of 128 layers: v is the base layer's area r f(r) + the tail's mass
// sqrt(pi / 2) erfc(r / sqrt 2), to 1e-12 relative (v is given to 15 digits), and the top layer, from x[127]
// up to f = 1, also has area v, to 1e-8 relative: r is given to 13 digits, and the 126 steps of the
// recursion from x[1] = r to x[127] amplify its rounding (the area is 1.2e-9 off in double precision).
TEST(Rng, ZigguratConstantsDescribe128LayersOfEqualArea) {
  const ReferenceNormal z;
  const double r = ReferenceNormal::kR, v = ReferenceNormal::kV;
  const double base =
      r * ReferenceNormal::F(r) + std::sqrt(std::numbers::pi / 2) * std::erfc(r / std::sqrt(2.0));
  EXPECT_NEAR(base, v, 1e-12 * v);
  EXPECT_NEAR(z.x(127) * (1.0 - ReferenceNormal::F(z.x(127))), v, 1e-8 * v);
}

// Rng::Normal and FillNormal give the reference ziggurat's deviates from the same raw numbers, in every way
// of making one (inside a layer, the wedges, the tail). The tolerance is 1e-12 relative (4500 ulp): the two
// evaluate the same formulas in a different order (x[i + 1] / x[i] against |x| < x[i + 1], an exp of a
// difference against a difference of exps in the wedge test), so their last bits may differ, while a wrong
// layer, table entry, sign or tail formula changes a deviate by 1e-3 or more, and a wrong accept or reject
// shifts the stream so that every later deviate differs.
TEST(Rng, NormalIsTheZigguratOfTheRawStream) {
  for (const std::uint64_t seed : {std::uint64_t{5}, std::uint64_t{2016}}) {
    Rng r(seed, RngDomain::kUser, 7, 1);
    Rng bulk(seed, RngDomain::kUser, 7, 1);
    ReferenceStream raw(seed, RngDomain::kUser, 7, 1);
    ReferenceNormal ref;
    std::vector<double> filled(200000);
    bulk.FillNormal(filled);
    for (size_t j = 0; j < filled.size(); ++j) {
      const double expected = ref.Draw(raw);
      const double got = r.Normal();
      ASSERT_NEAR(got, expected, 1e-12 * std::max(1.0, std::fabs(expected))) << "seed " << seed << ", " << j;
      ASSERT_EQ(filled[j], got) << j;
    }
    // Each way is taken many times: of the 64-bit numbers that start a draw, a share
    // sum_{i >= 1} (1 - x[i + 1] / x[i]) / 128 = 0.027 go to a wedge test and (1 - r f(r) / v) / 128 =
    // 5.7e-4 to the tail, about 5400 and 114 of 2e5; the bounds are about 10 (Poisson) standard
    // deviations below.
    EXPECT_GT(ref.wedge, 4500);
    EXPECT_GT(ref.tail, 10);
  }
}

TEST(Rng, UniformIsInUnitInterval) {
  Rng r(1, RngDomain::kUser);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
}

TEST(Rng, BelowIsUniform) {
  // Chi-squared over 10 cells with 1e5 draws: 9 degrees of freedom; 27.9 is the 0.999 quantile.
  Rng r(3, RngDomain::kUser);
  std::vector<int> counts(10, 0);
  const int draws = 100000;
  for (int i = 0; i < draws; ++i) {
    const auto v = r.Below(10);
    ASSERT_LT(v, 10u);
    ++counts[v];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / 10.0) * (c - draws / 10.0) / (draws / 10.0);
  EXPECT_LT(chi2, 27.9);
}

TEST(Rng, NormalHasStandardMomentsAndCdf) {
  // 2e6 draws: the standard error of the mean is 7e-4, of the variance 1e-3, of the fourth moment 7e-3;
  // the bounds are 5 standard errors. The CDF is checked in 12 cells by chi-squared (11 degrees of
  // freedom, 0.999 quantile 31.3), which catches a wrong ziggurat table or a broken tail.
  Rng r(5, RngDomain::kUser);
  const int n = 2000000;
  const double edges[] = {-3.5, -2.5, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.5, 3.5};
  std::vector<int> cells(12, 0);
  double m1 = 0, m2 = 0, m4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
    int c = 0;
    while (c < 11 && x >= edges[c]) ++c;
    ++cells[c];
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5 * 7.1e-4);
  EXPECT_NEAR(m2, 1.0, 5 * 1.0e-3);
  EXPECT_NEAR(m4, 3.0, 5 * 6.9e-3);
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double chi2 = 0;
  for (int c = 0; c < 12; ++c) {
    const double lo = c == 0 ? 0.0 : phi(edges[c - 1]);
    const double hi = c == 11 ? 1.0 : phi(edges[c]);
    const double expected = n * (hi - lo);
    chi2 += (cells[c] - expected) * (cells[c] - expected) / expected;
  }
  EXPECT_LT(chi2, 31.3);
}

}  // namespace
}  // namespace sges
