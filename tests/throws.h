// Checks of the std::invalid_argument a call throws: its message, whole or as returned.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace sges_test {

/// Returns the message of the std::invalid_argument f throws; "" if f returns.
inline std::string InvalidArgumentMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string();
}

/// Expects f to throw std::invalid_argument with exactly the message expected.
inline void ExpectRefused(const std::function<void()>& f, const std::string& expected) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected '" << expected << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

}  // namespace sges_test
