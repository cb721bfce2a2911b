#include "trifuse/fusion/fusion_strategies.hpp"

#include "trifuse/fusion/covariance_weighted_fusion.hpp"
#include "trifuse/fusion/gated_fusion.hpp"
#include "trifuse/fusion/kalman_fusion.hpp"

namespace trifuse::fusion {

void register_fusion_strategies(EstimatorRegistry& registry) {
  register_gated_fusion(registry);
  register_covariance_weighted_fusion(registry);
  register_kalman_fusion(registry);
}

}  // namespace trifuse::fusion
