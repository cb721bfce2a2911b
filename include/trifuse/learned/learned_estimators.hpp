// The learned layer's estimator types, registered by name with an EstimatorRegistry
// (eval::register_builtin_estimators calls this when the build has LibTorch).
#pragma once

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::learned {

/// Adds the learned layer's estimator types to `registry`. The network estimator
/// (learned_estimator, issue 7 part 6) registers here once it exists; until then the layer
/// provides the heatmaps, the network and its cost summary, and no estimator type.
void register_learned_estimators(EstimatorRegistry& registry);

}  // namespace trifuse::learned
