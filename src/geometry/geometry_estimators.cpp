#include "trifuse/geometry/geometry_estimators.hpp"

#include <ceres/version.h>
#include <pcl/pcl_config.h>

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  (void)registry;  // each estimator adds its line here as it lands
}

std::map<std::string, std::string> geometry_library_versions() {
  return {{"ceres", CERES_VERSION_STRING}, {"pcl", PCL_VERSION_PRETTY}, {"octomap", TRIFUSE_OCTOMAP_VERSION}};
}

}  // namespace trifuse::geometry
