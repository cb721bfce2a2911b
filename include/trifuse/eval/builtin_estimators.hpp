// Every estimator type this build has, registered by name: the geometry layer's (when built),
// the learned layer's and the fusion strategies as they land. The CLI, the harness, the
// contract tests and examples/embed_estimator all start from this one list.
#pragma once

#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::eval {

/// Adds every estimator type of this build to `registry`.
void register_builtin_estimators(EstimatorRegistry& registry);

/// The process-wide registry with every built-in type registered (idempotent, thread-safe).
EstimatorRegistry& builtin_registry();

}  // namespace trifuse::eval
