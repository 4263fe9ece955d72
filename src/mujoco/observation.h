// Building a task's observation from mjData (private to src/mujoco).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "sges/mujoco/task_spec.h"

namespace sges::mujoco::internal {

/// Returns whether field is one of ObservationPart::Field's enumerators.
bool IsField(ObservationPart::Field field);

/// Returns the length of the mjData array field of a model with these sizes (field must be valid).
int FieldSize(ObservationPart::Field field, int nq, int nv, int nbody);

/// Writes the observation parts describe, read from d (a model m's data), to out.
void WriteObservation(const std::vector<ObservationPart>& parts, const mjModel* m, const mjData* d,
                      double* out);

}  // namespace sges::mujoco::internal
