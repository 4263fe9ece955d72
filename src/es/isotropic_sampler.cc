#include "sges/es/isotropic_sampler.h"

namespace sges {

void IsotropicSampler::Sample(const SampleRequest& request, DirectionSet* out) {
  CheckSampleRequest(request, n_);
  AppendFullSpaceDirections(request, TableSlices(request, n_), n_, out);
}

}  // namespace sges
