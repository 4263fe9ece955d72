#include "sges/es/direction_sampler.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

namespace sges {

void DirectionSampler::SaveState(nlohmann::json* state) const { *state = nlohmann::json::object(); }

void DirectionSampler::LoadState(const nlohmann::json& state) {
  if (!state.is_object()) throw std::invalid_argument(name() + ": sampler state must be an object");
}

TableSlices::TableSlices(const SampleRequest& request, int n, int run)
    : table_(request.table),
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
  if (request.normalization == Normalization::kExactNorm) {
    scale = std::sqrt(static_cast<double>(n)) / Eigen::Map<const Eigen::VectorXd>(raw, n).norm();
  }
  out->raw.push_back(raw);
  out->scale.push_back(scale);
  out->origin.push_back(Origin::kFull);
}

void AppendFullSpaceDirections(const SampleRequest& request, const TableSlices& slices, int n,
                               DirectionSet* out) {
  for (int i = 0; i < request.count; ++i) {
    AppendFullSpaceDirection(slices(request.first_index + static_cast<std::uint64_t>(i)), request, n, out);
  }
}

}  // namespace sges
