// A check of a structured refusal (sges::Refusal): its field, value, reason and, when given, its key.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "sges/core/option_error.h"

namespace sges_test {

/// Returns success if r refuses field = value for reason (and under key, unless key is empty).
inline ::testing::AssertionResult IsRefusal(const sges::Refusal& r, const std::string& field,
                                            const std::string& value, const std::string& reason,
                                            const std::string& key = "") {
  if (r.field == field && r.value == value && r.reason == reason && (key.empty() || r.key == key)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "refusal {" << r.field << ", " << r.key << ", " << r.value << ", " << r.reason << "}, expected {"
         << field << ", " << key << ", " << value << ", " << reason << "}";
}

}  // namespace sges_test
