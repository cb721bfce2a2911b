// The geometry layer's estimators, registered by type name so experiments can name them:
// acoustic_trilateration, stereo_triangulation, wake_fit.
#pragma once

#include <map>
#include <string>

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::geometry {

/// Adds every estimator of this layer to `registry`.
void register_geometry_estimators(EstimatorRegistry& registry);

/// Versions of the libraries this layer was built with (Ceres, PCL, OctoMap), for run records.
std::map<std::string, std::string> geometry_library_versions();

}  // namespace trifuse::geometry
