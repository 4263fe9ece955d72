#include "sges/core/format.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "sges/core/rng.h"

namespace sges {
namespace {

TEST(Str, PrintsTheShortestExactForm) {
  EXPECT_EQ(Str(0.1), "0.1");
  EXPECT_EQ(Str(2.0), "2");
  EXPECT_EQ(Str(-0.5), "-0.5");
  EXPECT_EQ(Str(1e30), "1e+30");
  EXPECT_EQ(Str(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(Str(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(Str(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(Str(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(Str(7), "7");
  EXPECT_EQ(Str(std::int64_t{-9'000'000'000'000'000'000}), "-9000000000000000000");
}

// Error messages and the history CSV rely on it: every double reads back to the same bits.
TEST(Str, RoundTripsEveryDouble) {
  Rng rng(2016, RngDomain::kUser);
  for (int i = 0; i < 100000; ++i) {
    std::uint64_t bits = rng.NextU64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isnan(v)) continue;
    const std::string s = Str(v);
    double back = 0.0;
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), back);
    ASSERT_EQ(error, std::errc()) << s;
    ASSERT_EQ(end, s.data() + s.size()) << s;
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
  }
}

}  // namespace
}  // namespace sges
