#include "sges/es/direction_set.h"

#include <cmath>
#include <stdexcept>

#include "core/enum_names.h"
#include "core/validation.h"
#include "sges/core/format.h"

namespace sges {

namespace {
const internal::EnumNames<Origin> kOrigins{
    "Origin",
    {{Origin::kFullSpace, "full"}, {Origin::kSubspace, "subspace"}, {Origin::kComplement, "complement"}}};
const internal::EnumNames<Normalization> kNormalizations{
    "Normalization", {{Normalization::kGaussian, "gaussian"}, {Normalization::kExactNorm, "exact-norm"}}};
}  // namespace

std::string ToString(Origin origin) { return kOrigins.Name(origin); }

bool DirectionSet::IsValid(int count, std::string* why) const {
  const auto fail = internal::Refuser(why);
  const auto entries = [](const auto& field) { return Str(static_cast<std::int64_t>(field.size())); };
  if (static_cast<std::int64_t>(raw.size()) != count)
    return fail("raw has " + entries(raw) + " entries for the " + Str(count) + " directions asked for");
  if (scale.size() != raw.size())
    return fail("scale has " + entries(scale) + " entries for " + Str(count) + " directions");
  if (origin.size() != raw.size())
    return fail("origin has " + entries(origin) + " entries for " + Str(count) + " directions");
  for (int i = 0; i < count; ++i) {
    if (raw[i] == nullptr) return fail("raw[" + Str(i) + "] is null");
    if (!std::isfinite(scale[i])) return fail("scale[" + Str(i) + "] = " + Str(scale[i]) + " must be finite");
    if (!kOrigins.Has(origin[i])) return fail(kOrigins.NotOne("origin[" + Str(i) + "]", origin[i]));
  }
  return true;
}

std::string ToString(Normalization normalization) { return kNormalizations.Name(normalization); }

Normalization NormalizationFromString(const std::string& text) {
  return kNormalizations.Parse(text, "normalization");
}

}  // namespace sges
