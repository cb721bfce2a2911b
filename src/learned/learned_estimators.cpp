#include "trifuse/learned/learned_estimators.hpp"

namespace trifuse::learned {

void register_learned_estimators(EstimatorRegistry& registry) {
  // learned_estimator (a trained checkpoint behind the Estimator interface) is added here with
  // issue 7 part 6; the layer has no estimator type before it.
  (void)registry;
}

}  // namespace trifuse::learned
