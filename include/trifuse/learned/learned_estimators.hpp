// The learned layer's estimator types, registered by name with an EstimatorRegistry
// (eval::register_builtin_estimators calls this when the build has LibTorch).
#pragma once

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::learned {

/// Adds the learned layer's estimator types to `registry`: `learned_net` (LearnedEstimator).
void register_learned_estimators(EstimatorRegistry& registry);

}  // namespace trifuse::learned
