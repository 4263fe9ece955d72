#include "sges/es/isotropic_sampler.h"

namespace sges {

void IsotropicSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  const TableSlices slices(request, n_);
  for (int i = 0; i < request.count; ++i) {
    AppendFullSpaceDirection(slices(request.first_index + static_cast<std::uint64_t>(i)), request, n_, out);
  }
}

}  // namespace sges
