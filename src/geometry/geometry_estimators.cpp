#include "trifuse/geometry/geometry_estimators.hpp"

#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  register_wake_fit(registry);
}

}  // namespace trifuse::geometry
