#include "trifuse/learned/learned_estimators.hpp"

#include "trifuse/learned/learned_estimator.hpp"

namespace trifuse::learned {

void register_learned_estimators(EstimatorRegistry& registry) { register_learned_estimator(registry); }

}  // namespace trifuse::learned
