// The geometry layer's estimators, registered by type name so experiments can name them:
// acoustic_trilateration, stereo_triangulation, wake_fit.
#pragma once

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::geometry {

/// Adds every estimator of this layer to `registry`.
void register_geometry_estimators(EstimatorRegistry& registry);

}  // namespace trifuse::geometry
