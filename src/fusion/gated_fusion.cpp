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
    : name_(spec.name), options_(std::move(options)),
      members_(std::make_unique<Members>(options_.members, spec, "members")) {}

GatedFusion::GatedFusion(const GatedFusion& other, std::unique_ptr<Members> members)
    : name_(other.name_), options_(other.options_), members_(std::move(members)) {}

GatedFusion::~GatedFusion() = default;

Modalities GatedFusion::fit_modalities() const { return members_->fit_modalities(); }
void GatedFusion::fit(const LabelledSource& train) { members_->fit(train); }
void GatedFusion::reset() { members_->reset(); }

std::unique_ptr<Estimator> GatedFusion::clone() const {
  auto m = std::make_unique<Members>();
  if (!members_->clone_into(*m)) return nullptr;
  return std::unique_ptr<Estimator>(new GatedFusion(*this, std::move(m)));
}

Estimate GatedFusion::estimate_impl(const Observation& obs) {
  std::vector<std::pair<std::string, Estimate>> tried;
  for (std::size_t i = 0; i < members_->size(); ++i) {
    Estimator& m = (*members_)[i];
    Estimate e = m.estimate(obs);
    if (e.valid && options_.require_covariance && !is_spd(e.covariance_m2)) {
      e = Estimate::invalid("covariance is not finite SPD");
    }
    if (e.valid) {
      e.timings.stages_ms.emplace_back(m.name(), e.timings.total_ms);
      return e;
    }
    tried.emplace_back(m.name(), std::move(e));
  }
  return Estimate::invalid("no member is valid (" + invalid_reasons(tried) + ")");
}

void register_gated_fusion(EstimatorRegistry& registry) {
  registry.add("gated", "ordered fallback over member estimators, by modality and validity",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 auto o = config::load<GatedFusionOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<GatedFusion>(spec, std::move(o));
               });
}

}  // namespace trifuse::fusion
