#include "trifuse/fusion/member_fusion.hpp"

#include "members.hpp"
#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::fusion {

MemberFusion::MemberFusion(std::string name, std::unique_ptr<Members> members)
    : name_(std::move(name)), members_(std::move(members)) {}

MemberFusion::~MemberFusion() = default;

Modalities MemberFusion::fit_modalities() const { return members_->fit_modalities(); }
PressureWindowShape MemberFusion::pressure_window() const { return members_->pressure_window(); }
void MemberFusion::fit(const LabelledSource& train) { members_->fit(train); }
void MemberFusion::reset() { members_->reset(); }

Estimate MemberFusion::estimate_impl(const Observation& obs) {
  members_->take_recalled_ms();  // nothing left over from a call that threw
  Estimate e = fuse(obs);
  e.timings.recalled_ms = members_->take_recalled_ms();
  return e;
}

std::unique_ptr<Members> MemberFusion::clone_members() const {
  auto m = std::make_unique<Members>();
  if (!members_->clone_into(*m)) return nullptr;
  return m;
}

YAML::Node MemberFusion::fitted_strategy(const std::string& type, YAML::Node options, const std::string& members_key,
                                         bool single, const std::string& dir) const {
  const YAML::Node members = members_->fitted_configs(dir);
  if (!members.IsSequence()) return YAML::Node();
  options[members_key] = single ? members[0] : members;
  return estimator_config(type, name_, options);
}

}  // namespace trifuse::fusion
