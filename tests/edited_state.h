// Helpers of the LoadState tests: a saved state with one field edited by hand, and its expected refusal.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace sges::testing {

/// Returns the state object.SaveState writes.
template <typename T>
nlohmann::json SavedState(const T& object) {
  nlohmann::json state;
  object.SaveState(&state);
  return state;
}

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

/// Pushes estimate(0), ..., estimate(pushes - 1) into a and estimate(9) into b, so that b, which the test
/// loads states into, differs from a; returns a's saved state.
template <typename T, typename Estimate>
nlohmann::json SavedAfterPushes(int pushes, T& a, T& b, Estimate estimate) {
  for (int i = 0; i < pushes; ++i) a.Push(estimate(i));
  b.Push(estimate(9));
  nlohmann::json saved;
  a.SaveState(&saved);
  return saved;
}

/// Saves a, expects its scale exponent in the state, loads the state (through its text) into b and expects
/// b to have a's exponent; returns the state.
template <typename T>
nlohmann::json ExpectExponentRoundTrips(const T& a, T& b) {
  nlohmann::json saved;
  a.SaveState(&saved);
  EXPECT_EQ(saved.at("exponent"), a.exponent());
  b.LoadState(nlohmann::json::parse(saved.dump()));
  EXPECT_EQ(b.exponent(), a.exponent());
  return saved;
}

}  // namespace sges::testing
