#include "trifuse/geometry/geometry_estimators.hpp"

#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  register_acoustic_trilateration(registry);
}

}  // namespace trifuse::geometry
