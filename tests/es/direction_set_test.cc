// Tests of DirectionSet: its validity check and the names of origins and normalizations.
#include "sges/es/direction_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sges {
namespace {

// Three full-space directions that all point at the same vector.
DirectionSet Three(const double* raw) {
  DirectionSet set;
  for (int i = 0; i < 3; ++i) {
    set.raw.push_back(raw);
    set.scale.push_back(1.0);
    set.origin.push_back(Origin::kFullSpace);
  }
  return set;
}

TEST(DirectionSet, IsValidNamesTheFieldAndValue) {
  const double v[2] = {1.0, -1.0};
  std::string why;
  EXPECT_TRUE(Three(v).IsValid(3, &why));
  EXPECT_FALSE(Three(v).IsValid(4, &why));
  EXPECT_EQ(why, "raw has 3 entries for the 4 directions asked for");
  DirectionSet set = Three(v);
  set.scale.pop_back();
  EXPECT_FALSE(set.IsValid(3, &why));
  EXPECT_EQ(why, "scale has 2 entries for 3 directions");
  set = Three(v);
  set.origin.push_back(Origin::kSubspace);
  EXPECT_FALSE(set.IsValid(3, &why));
  EXPECT_EQ(why, "origin has 4 entries for 3 directions");
  set = Three(v);
  set.raw[1] = nullptr;
  EXPECT_FALSE(set.IsValid(3, &why));
  EXPECT_EQ(why, "raw[1] is null");
  set = Three(v);
  set.scale[2] = INFINITY;
  EXPECT_FALSE(set.IsValid(3, &why));
  EXPECT_EQ(why, "scale[2] = inf must be finite");
  set = Three(v);
  set.origin[0] = static_cast<Origin>(7);
  EXPECT_FALSE(set.IsValid(3, &why));
  EXPECT_EQ(why, "origin[0] = 7 is not an Origin (full, subspace or complement)");
  // Zero and negative scales are directions too (-eps is the pair swapped); the raw entries are not read.
  set = Three(v);
  set.scale[0] = 0.0;
  set.scale[1] = -2.0;
  set.origin[2] = Origin::kComplement;
  EXPECT_TRUE(set.IsValid(3, nullptr));
  EXPECT_TRUE(DirectionSet{}.IsValid(0, nullptr));
}

// A normalization cast in from an integer was named exact-norm, which parses as valid (a config written
// with it would have been read back as exact-norm); it is now named as invalid, and so is an origin.
TEST(DirectionSet, ToStringNamesAValueOutsideTheEnumAsInvalid) {
  EXPECT_EQ(ToString(static_cast<Normalization>(9)), "invalid Normalization (9)");
  EXPECT_THROW(NormalizationFromString(ToString(static_cast<Normalization>(9))), std::invalid_argument);
  for (Normalization n : {Normalization::kGaussian, Normalization::kExactNorm}) {
    EXPECT_EQ(NormalizationFromString(ToString(n)), n);
  }
  EXPECT_EQ(ToString(static_cast<Origin>(3)), "invalid Origin (3)");
  EXPECT_EQ(ToString(Origin::kFullSpace), "full");
  EXPECT_EQ(ToString(Origin::kSubspace), "subspace");
  EXPECT_EQ(ToString(Origin::kComplement), "complement");
}

}  // namespace
}  // namespace sges
