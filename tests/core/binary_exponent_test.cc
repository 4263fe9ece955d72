#include "sges/core/binary_exponent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace sges {
namespace {

TEST(BinaryExponent, LargestEntryExponentIsTheBinaryExponentOfTheLargestEntry) {
  EXPECT_EQ(LargestEntryExponent(Eigen::Vector3d(0.5, -3.0, 1.0)), 2);  // 3 in [2, 4)
  EXPECT_EQ(LargestEntryExponent(Eigen::Vector2d(std::ldexp(1.0, 700), 1.0)), 701);
  EXPECT_EQ(LargestEntryExponent(Eigen::Vector2d(0.0, -std::ldexp(1.0, -1074))), -1073);
  EXPECT_EQ(LargestEntryExponent(Eigen::VectorXd::Zero(3)), kZeroVectorExponent);
  EXPECT_EQ(LargestEntryExponent(Eigen::Vector2d(INFINITY, 1.0)), 0);
  EXPECT_EQ(LargestEntryExponent(Eigen::VectorXd(0)), 0);
}

TEST(BinaryExponent, SavedExponentIsAnIntegerWithinTheDoublesExponents) {
  for (const int e : {0, 7, -1074, 1024}) EXPECT_TRUE(IsSavedBinaryExponent(e)) << e;
  for (const nlohmann::json& bad : {nlohmann::json(2.5), nlohmann::json(-1075), nlohmann::json(1025),
                                    nlohmann::json(1e300), nlohmann::json("7"), nlohmann::json(nullptr)}) {
    EXPECT_FALSE(IsSavedBinaryExponent(bad)) << bad.dump();
  }
}

}  // namespace
}  // namespace sges
