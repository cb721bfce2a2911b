#include "trifuse/eval/builtin_estimators.hpp"

#include <mutex>

#include "trifuse/fusion/fusion_strategies.hpp"

#if TRIFUSE_HAS_GEOMETRY
#include "trifuse/geometry/geometry_estimators.hpp"
#endif
#if TRIFUSE_HAS_LEARNED
#include "trifuse/learned/learned_estimators.hpp"
#endif

namespace trifuse::eval {

void register_builtin_estimators(EstimatorRegistry& registry) {
#if TRIFUSE_HAS_GEOMETRY
  geometry::register_geometry_estimators(registry);
#endif
#if TRIFUSE_HAS_LEARNED
  learned::register_learned_estimators(registry);
#endif
  fusion::register_fusion_strategies(registry);
}

EstimatorRegistry& builtin_registry() {
  static std::once_flag once;
  std::call_once(once, [] { register_builtin_estimators(EstimatorRegistry::global()); });
  return EstimatorRegistry::global();
}

}  // namespace trifuse::eval
