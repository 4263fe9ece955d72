#include "sges/core/load_or_keep.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace sges {
namespace {

// Two fields loaded one after the other, so that a bad second one fails after the first was replaced.
struct Pair {
  int a = 1, b = 2;
  void Save(nlohmann::json* out) const { *out = {{"a", a}, {"b", b}}; }
  void LoadUnchecked(const nlohmann::json& in) {
    a = in.at("a").get<int>();
    b = in.at("b").get<int>();
    if (b < 0) throw std::invalid_argument("Pair: b = " + std::to_string(b) + " must be >= 0");
  }
  void Load(const nlohmann::json& in) {
    LoadOrKeep(
        in, "Pair", [this](nlohmann::json* out) { Save(out); },
        [this](const nlohmann::json& s) { LoadUnchecked(s); });
  }
};

TEST(LoadOrKeep, LoadsAGoodState) {
  Pair p;
  p.Load({{"a", 5}, {"b", 6}});
  EXPECT_EQ(p.a, 5);
  EXPECT_EQ(p.b, 6);
}

TEST(LoadOrKeep, ARejectedStateLeavesTheObjectAndKeepsTheMessage) {
  Pair p;
  try {
    p.Load({{"a", 5}, {"b", -1}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Pair: b = -1 must be >= 0");
  }
  EXPECT_EQ(p.a, 1);
  EXPECT_EQ(p.b, 2);
}

TEST(LoadOrKeep, AMalformedStateIsAnInvalidArgumentNamingWho) {
  Pair p;
  for (const nlohmann::json& bad : {nlohmann::json{{"a", 5}}, nlohmann::json{{"a", 5}, {"b", "x"}}}) {
    try {
      p.Load(bad);
      FAIL() << "no exception for " << bad.dump();
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("Pair: malformed state (", 0), 0u) << e.what();
    }
    EXPECT_EQ(p.a, 1);
    EXPECT_EQ(p.b, 2);
  }
}

}  // namespace
}  // namespace sges
