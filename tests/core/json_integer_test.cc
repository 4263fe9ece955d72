#include "sges/core/json_integer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

namespace sges {
namespace {

using nlohmann::json;

TEST(JsonInteger, ReadsIntegersInRangeExactly) {
  EXPECT_EQ(JsonInteger<int>(json(5)), 5);
  EXPECT_EQ(JsonInteger<int>(json(-3)), -3);
  EXPECT_EQ(JsonInteger<int>(json(3.0)), 3);  // an integral float
  EXPECT_EQ(JsonInteger<int>(json(-2147483648.0)), std::numeric_limits<int>::min());
  EXPECT_EQ(JsonInteger<int>(json(2147483647)), std::numeric_limits<int>::max());
  EXPECT_EQ(JsonInteger<std::int64_t>(json(std::numeric_limits<std::int64_t>::min())),
            std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(JsonInteger<std::uint64_t>(json(std::numeric_limits<std::uint64_t>::max())),
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(JsonInteger<std::uint64_t>(json(9007199254740992.0)), 9007199254740992u);  // 2^53
}

// What get<int>() would truncate (2.5 -> 2), wrap (2^32 + 5 -> 5) or convert with undefined behaviour (NaN,
// 1e300, 2^31 as a float), and what it would take from another type (true -> 1).
TEST(JsonInteger, RefusesAnythingElseWithATypeError) {
  const json refused[] = {
      json(2.5),           json(1e300),        json(std::numeric_limits<double>::quiet_NaN()),
      json(-INFINITY),     json(2147483648.0), json(4294967301LL),
      json(-2147483649LL), json(nullptr),      json("7"),
      json(true),          json::array({1}),   json::object()};
  for (const json& j : refused) {
    EXPECT_THROW(JsonInteger<int>(j), json::type_error) << j.dump();
  }
  EXPECT_THROW(JsonInteger<std::uint64_t>(json(-1)), json::type_error);
  EXPECT_THROW(JsonInteger<std::uint64_t>(json(18446744073709551616.0)), json::type_error);  // 2^64
  EXPECT_THROW(JsonInteger<std::int64_t>(json(9223372036854775808.0)), json::type_error);    // 2^63
  EXPECT_THROW(JsonInteger<std::int64_t>(json(std::numeric_limits<std::uint64_t>::max())), json::type_error);
  try {
    JsonInteger<int>(json(2.5));
  } catch (const json::type_error& e) {
    EXPECT_STREQ(
        e.what(),
        "[json.exception.type_error.302] type must be an integer in [-2147483648, 2147483647], but is 2.5");
  }
}

// A counter one increment from overflow is refused: a run goes on counting from what it loads.
TEST(JsonCounter, AcceptsCountsUpTo2To53) {
  EXPECT_EQ(JsonCounter(json(0)), 0);
  EXPECT_EQ(JsonCounter(json(-4)), -4);  // left to the caller, whose message names the field
  EXPECT_EQ(JsonCounter(json(kMaxSavedCount)), kMaxSavedCount);
  EXPECT_THROW(JsonCounter(json(kMaxSavedCount + 1)), json::type_error);
  EXPECT_THROW(JsonCounter(json(std::numeric_limits<std::int64_t>::max())), json::type_error);
  EXPECT_THROW(JsonCounter(json(std::numeric_limits<std::uint64_t>::max())), json::type_error);
  EXPECT_THROW(JsonCounter(json(0.5)), json::type_error);
}

}  // namespace
}  // namespace sges
