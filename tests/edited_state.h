// Helpers of the LoadState tests: a saved state with one field edited by hand, and its expected refusal.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace sges::testing {

/// Returns state with the field at pointer (a JSON pointer such as "/sampler/alpha") set to value.
inline nlohmann::json Edited(nlohmann::json state, const std::string& pointer, const nlohmann::json& value) {
  state[nlohmann::json::json_pointer(pointer)] = value;
  return state;
}

/// Expects object.LoadState(state) to throw std::invalid_argument whose message contains what, and to leave
/// everything object.SaveState writes bit for bit as it was (CBOR keeps NaN and infinities apart).
template <typename T>
void ExpectRefusedAndKept(T& object, const nlohmann::json& state, const std::string& what) {
  nlohmann::json before, after;
  object.SaveState(&before);
  try {
    object.LoadState(state);
    ADD_FAILURE() << "no exception, expected one saying '" << what << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  object.SaveState(&after);
  EXPECT_EQ(nlohmann::json::to_cbor(after), nlohmann::json::to_cbor(before)) << what;
}

}  // namespace sges::testing
