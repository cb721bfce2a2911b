#include "trifuse/geometry/geometry_estimators.hpp"

#include <ceres/version.h>
#include <pcl/pcl_config.h>

#include "trifuse/geometry/acoustic_trilateration.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {

void register_geometry_estimators(EstimatorRegistry& registry) {
  register_acoustic_trilateration(registry);
  register_stereo_triangulation(registry);
  register_wake_fit(registry);
}

std::map<std::string, std::string> geometry_library_versions() {
  return {{"ceres", CERES_VERSION_STRING}, {"pcl", PCL_VERSION_PRETTY}, {"octomap", TRIFUSE_OCTOMAP_VERSION}};
}

}  // namespace trifuse::geometry
