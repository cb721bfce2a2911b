#include "trifuse/fusion/gated_fusion.hpp"

#include "members.hpp"
#include "trifuse/core/config.hpp"

namespace trifuse::fusion {

std::vector<Problem> GatedFusionOptions::validate() const {
  Problems p;
  p.require(members.IsSequence() && members.size() > 0, "members", "must be a non-empty list of {type: ...}");
  return p.take();
}

GatedFusion::GatedFusion(const EstimatorSpec& spec, GatedFusionOptions options)
    : MemberFusion(spec.name, std::make_unique<Members>(options.members, spec, "members")), options_(std::move(options)) {}

GatedFusion::GatedFusion(const GatedFusion& other, std::unique_ptr<Members> members)
    : MemberFusion(other.name(), std::move(members)), options_(other.options_) {}

std::unique_ptr<Estimator> GatedFusion::clone() const {
  auto m = clone_members();
  return m ? std::unique_ptr<Estimator>(new GatedFusion(*this, std::move(m))) : nullptr;
}

YAML::Node GatedFusion::fitted_config(const std::string& dir) const {
  return fitted_strategy("gated", config::to_yaml(options_), "members", false, dir);
}

Estimate GatedFusion::fuse(const Observation& obs) {
  std::vector<std::pair<std::string, Estimate>> tried;
  for (std::size_t i = 0; i < members().size(); ++i) {
    Estimator& m = members()[i];
    Estimate e = members().estimate(i, obs);
    if (e.valid && options_.require_covariance && !is_finite_spd(e.covariance_m2)) {
      e = Estimate::invalid("covariance is not finite SPD", InvalidReason::kInternalError);
    }
    if (e.valid) {
      e.timings.stages_ms.emplace_back(m.name(), e.timings.total_ms);
      return e;
    }
    tried.emplace_back(m.name(), std::move(e));
  }
  return Estimate::invalid("no member is valid (" + invalid_reasons(tried) + ")", combined_reason(tried));
}

void register_gated_fusion(EstimatorRegistry& registry) {
  registry.add("gated", "ordered fallback over member estimators, by modality and validity",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 auto o = config::load<GatedFusionOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<GatedFusion>(spec, std::move(o));
               },
               [] { return config::to_yaml(GatedFusionOptions{}); });
}

}  // namespace trifuse::fusion
