#include "sges/es/direction_sampler.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "core/validation.h"
#include "sges/core/format.h"

namespace sges {
namespace {

// The table of request, once it is known to hold slices of n entries.
const NoiseTable* SlicedTable(const SampleRequest& request, int n) {
  if (request.table == nullptr) throw std::invalid_argument("TableSlices: the request's table is null");
  if (n < 1 || n > request.table->size()) {
    throw std::invalid_argument("TableSlices: slices of n = " + Str(n) + " entries do not fit a table of " +
                                Str(request.table->size()));
  }
  return request.table;
}

// Whether request asks for exact-norm directions; throws for a normalization that names no enumerator.
bool ExactNorm(const SampleRequest& request) {
  if (request.normalization == Normalization::kExactNorm) return true;
  if (request.normalization == Normalization::kGaussian) return false;
  CheckSampleRequest(request, 1);  // names the value
  return false;
}

}  // namespace

bool SampleRequest::IsValid(int n, std::string* why) const {
  const auto fail = internal::Refuser(why);
  if (normalization != Normalization::kGaussian && normalization != Normalization::kExactNorm) {
    return fail("normalization = " + Str(static_cast<int>(normalization)) +
                " is not a Normalization (gaussian or exact-norm)");
  }
  if (count < 0) return fail("count = " + Str(count) + " must be >= 0");
  if (table == nullptr) return fail("table is null");
  if (table->size() < n) {
    return fail("table has " + Str(table->size()) + " entries, fewer than the dimension n = " + Str(n));
  }
  return true;
}

void CheckSampleRequest(const SampleRequest& request, int n) {
  internal::Validated("SampleRequest", request, n);
}

void DirectionSampler::SaveState(nlohmann::json* state) const { *state = nlohmann::json::object(); }

void DirectionSampler::LoadState(const nlohmann::json& state) {
  if (!state.is_object()) throw std::invalid_argument(name() + ": sampler state must be an object");
}

TableSlices::TableSlices(const SampleRequest& request, int n, int run)
    : table_(SlicedTable(request, n)),
      base_(0),
      span_(static_cast<std::uint64_t>(request.table->size() - n + 1)),
      n_(static_cast<std::uint64_t>(n)) {
  // The last indices of the direction streams are never a direction's: their first numbers are the bases.
  Rng rng(request.seed, request.domain, request.stream,
          std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(run));
  base_ = rng.Below(span_);
}

std::int64_t DistinctSlices(std::int64_t size, int n) {
  const std::int64_t span = size - n + 1;
  if (span < 1) return 0;
  return span / std::gcd(static_cast<std::int64_t>(n) % span, span);
}

void AppendFullSpaceDirection(const double* raw, const SampleRequest& request, int n, DirectionSet* out) {
  double scale = 1.0;
  if (ExactNorm(request)) {
    scale = std::sqrt(static_cast<double>(n)) / Eigen::Map<const Eigen::VectorXd>(raw, n).norm();
  }
  out->raw.push_back(raw);
  out->scale.push_back(scale);
  out->origin.push_back(Origin::kFullSpace);
}

void AppendFullSpaceDirections(const SampleRequest& request, const TableSlices& slices, int n,
                               DirectionSet* out) {
  for (int i = 0; i < request.count; ++i) {
    AppendFullSpaceDirection(slices(request.first_index + static_cast<std::uint64_t>(i)), request, n, out);
  }
}

}  // namespace sges
