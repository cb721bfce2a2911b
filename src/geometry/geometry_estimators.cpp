#include "trifuse/geometry/geometry_estimators.hpp"

#include "trifuse/geometry/stereo_triangulation.hpp"

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  register_stereo_triangulation(registry);
}

}  // namespace trifuse::geometry
