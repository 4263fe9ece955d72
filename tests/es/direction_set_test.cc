// Tests of the names of a direction's origin and of the normalizations.
#include "sges/es/direction_set.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace sges {
namespace {

// A normalization cast in from an integer was named exact-norm, which parses as valid (a config written
// with it would have been read back as exact-norm); it is now named as invalid, and so is an origin.
TEST(DirectionSet, ToStringNamesAValueOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<Normalization>(9)), "invalid Normalization (9)");
  EXPECT_THROW(NormalizationFromString(ToString(static_cast<Normalization>(9))), std::invalid_argument);
  for (Normalization n : {Normalization::kGaussian, Normalization::kExactNorm}) {
    EXPECT_EQ(NormalizationFromString(ToString(n)), n);
  }
  EXPECT_EQ(ToString(static_cast<Origin>(3)), "invalid Origin (3)");
  EXPECT_EQ(ToString(Origin::kFull), "full");
  EXPECT_EQ(ToString(Origin::kSubspace), "subspace");
  EXPECT_EQ(ToString(Origin::kComplement), "complement");
}

}  // namespace
}  // namespace sges
