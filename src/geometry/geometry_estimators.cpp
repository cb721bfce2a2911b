#include "trifuse/geometry/geometry_estimators.hpp"

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  (void)registry;  // each estimator adds its line here as it lands
}

}  // namespace trifuse::geometry
