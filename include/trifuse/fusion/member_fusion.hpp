// MemberFusion: what every fusion strategy shares: its name, its member estimators (built
// through the registry from config), and handing fit, reset and the fit modalities on to them.
// A strategy needs no modality of its own (each member checks its own), so required() is empty.
// Strategies implement fuse() and ask their members through members().estimate(i, obs), so that
// an estimate the harness already made is recalled, and its time charged, not redone.
#pragma once

#include <memory>
#include <string>

#include "trifuse/core/estimator.hpp"

namespace trifuse::fusion {

class Members;

class MemberFusion : public Estimator {
 public:
  ~MemberFusion() override;
  std::string name() const override { return name_; }
  Modalities required() const override { return Modalities(); }
  Modalities fit_modalities() const override;
  /// The members' common pressure window.
  PressureWindowShape pressure_window() const override;
  void fit(const LabelledSource& train) override;
  /// Resets every member; strategies with state of their own extend it.
  void reset() override;

 protected:
  MemberFusion(std::string name, std::unique_ptr<Members> members);
  /// The strategy's estimate of `obs` from its members.
  virtual Estimate fuse(const Observation& obs) = 0;
  /// fuse(), with the time of recalled member estimates charged to the result.
  Estimate estimate_impl(const Observation& obs) final;
  Members& members() { return *members_; }
  const Members& members() const { return *members_; }
  /// Copies of the members for clone(); nullptr when one of them cannot be cloned.
  std::unique_ptr<Members> clone_members() const;
  /// The strategy's fitted config: `options` (its own, as a mapping) with the list under
  /// `members_key` replaced by the members' fitted configs (a single mapping when `single`);
  /// null when a member cannot be saved.
  YAML::Node fitted_strategy(const std::string& type, YAML::Node options, const std::string& members_key, bool single,
                             const std::string& dir) const;

 private:
  std::string name_;
  std::unique_ptr<Members> members_;
};

}  // namespace trifuse::fusion
