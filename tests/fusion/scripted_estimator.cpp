#include "scripted_estimator.hpp"

#include "trifuse/fusion/fusion_strategies.hpp"

namespace trifuse::fusion::testing {

EstimatorRegistry make_registry() {
  EstimatorRegistry r;
  register_fusion_strategies(r);
  r.add("scripted", "answers from a table", [](const EstimatorSpec& s) -> std::unique_ptr<Estimator> {
    const auto o = config::load<ScriptedOptions>(s.options, s.source, s.path);
    Modalities m;
    if (const auto p = parse_modality(o.needs)) m = *p;
    return std::make_unique<Scripted>(s.name, m);
  });
  return r;
}

}  // namespace trifuse::fusion::testing
