// The fusion layer's strategies, registered by type name: gated, covariance_weighted, kalman.
// Each is an Estimator over member estimators named in config; none names a concrete one.
#pragma once

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::fusion {

/// Adds every strategy of this layer to `registry`.
void register_fusion_strategies(EstimatorRegistry& registry);

}  // namespace trifuse::fusion
