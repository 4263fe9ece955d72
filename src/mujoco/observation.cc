// Observations: mjData arrays concatenated, leading entries skipped, values clipped.
#include "observation.h"

#include <algorithm>
#include <cmath>

namespace sges::mujoco {
namespace internal {
namespace {

using Field = ObservationPart::Field;

const double* FieldData(Field field, const mjData* d) {
  switch (field) {
    case Field::kQpos:
      return d->qpos;
    case Field::kQvel:
      return d->qvel;
    case Field::kCinert:
      return d->cinert;
    case Field::kCvel:
      return d->cvel;
    case Field::kQfrcActuator:
      return d->qfrc_actuator;
    case Field::kCfrcExt:
      return d->cfrc_ext;
  }
  return nullptr;
}

}  // namespace

bool IsField(Field field) {
  switch (field) {
    case Field::kQpos:
    case Field::kQvel:
    case Field::kCinert:
    case Field::kCvel:
    case Field::kQfrcActuator:
    case Field::kCfrcExt:
      return true;
  }
  return false;
}

int FieldSize(Field field, int nq, int nv, int nbody) {
  switch (field) {
    case Field::kQpos:
      return nq;
    case Field::kQvel:
    case Field::kQfrcActuator:
      return nv;
    case Field::kCinert:
      return 10 * nbody;
    case Field::kCvel:
    case Field::kCfrcExt:
      return 6 * nbody;
  }
  return 0;
}

void WriteObservation(const std::vector<ObservationPart>& parts, const mjModel* m, const mjData* d,
                      double* out) {
  for (const ObservationPart& part : parts) {
    const double* begin = FieldData(part.field, d) + part.skip;
    const double* end = FieldData(part.field, d) + FieldSize(part.field, m->nq, m->nv, m->nbody);
    if (std::isinf(part.clip)) {
      out = std::copy(begin, end, out);
    } else {
      out = std::transform(begin, end, out, [&](double x) { return std::clamp(x, -part.clip, part.clip); });
    }
  }
}

}  // namespace internal

int ObservationSize(const TaskSpec& spec) {
  int size = 0;
  for (const ObservationPart& part : spec.observation) {
    size += internal::FieldSize(part.field, spec.nq, spec.nv, spec.nbody) - part.skip;
  }
  return size;
}

}  // namespace sges::mujoco
