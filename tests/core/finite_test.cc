#include "sges/core/finite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sges {
namespace {

// Returns the message RequireFinite throws, or "" if it does not.
std::string Message(const std::vector<double>& entries, std::string_view why = {}) {
  try {
    RequireFinite("saved x", entries, why);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RequireFinite, AcceptsFiniteEntriesOfAnySize) {
  EXPECT_EQ(Message({}), "");
  EXPECT_EQ(Message({0.0, -1e308, 4.9e-324}), "");
}

TEST(RequireFinite, NamesTheFirstNonFiniteEntry) {
  EXPECT_EQ(Message({1.0, INFINITY, NAN}), "saved x[1] = inf must be finite");
  EXPECT_EQ(Message({NAN, -INFINITY}), "saved x[0] = nan must be finite");
  EXPECT_EQ(Message({2.0, -INFINITY}, " (a sum of finite terms)"),
            "saved x[1] = -inf must be finite (a sum of finite terms)");
}

}  // namespace
}  // namespace sges
