// Members: the estimators a fusion strategy combines, built through the registry from the
// strategy's `members:` list, fitted, cloned and asked together. Private to the fusion layer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::fusion {

class Members {
 public:
  Members() = default;
  /// Builds every node of `list` (a sequence of {type, name, ...}) through spec.registry, the
  /// node path being `<spec.path>.<key>[i]`. Throws ConfigError when the list is empty or a
  /// member cannot be built.
  Members(const YAML::Node& list, const EstimatorSpec& spec, const std::string& key);
  /// One member from a mapping node (`<spec.path>.<key>`).
  static Members single(const YAML::Node& node, const EstimatorSpec& spec, const std::string& key);

  std::size_t size() const { return list_.size(); }
  Estimator& operator[](std::size_t i) { return *list_[i]; }
  const Estimator& operator[](std::size_t i) const { return *list_[i]; }

  /// The pressure window every member reads (the constructor refuses members that differ).
  PressureWindowShape pressure_window() const;
  /// What the members need together to be fitted.
  Modalities fit_modalities() const;
  /// Fits every member, through spec.fit_memo when the strategy was built with one.
  void fit(const LabelledSource& train);
  /// Member i's estimate of `obs`: recalled from the memo's EstimateMemo when an estimator fitted
  /// under the same key already made it (the harness records the listed estimators'), else
  /// computed. The time of recalled work accumulates for take_recalled_ms().
  Estimate estimate(std::size_t i, const Observation& obs);
  /// The recalled members' time since the last call [ms], for the strategy's own timings.
  double take_recalled_ms();
  void reset();
  /// Copies of every member; false when one cannot be cloned.
  bool clone_into(Members& out) const;
  /// Every member's Estimator::fitted_config(dir), as a sequence; null when one cannot be saved.
  YAML::Node fitted_configs(const std::string& dir) const;

 private:
  std::vector<std::unique_ptr<Estimator>> list_;
  std::vector<YAML::Node> nodes_;     ///< each member's config, the memo's key
  std::shared_ptr<FitMemo> memo_;     ///< null: each member fits itself
  std::vector<std::string> keys_;     ///< each member's fit key in memo_ (empty: not shared)
  double recalled_ms_ = 0.0;
};

/// A one-line summary of why each invalid member was invalid: "a: no echo; b: no wake".
std::string invalid_reasons(const std::vector<std::pair<std::string, Estimate>>& results);
/// The code of a fusion none of whose members is valid: the gravest of the members' codes
/// (internal error, then bad input, not detected, not ready, missing modality), so that a
/// member's bug is never hidden behind the others' silence.
InvalidReason combined_reason(const std::vector<std::pair<std::string, Estimate>>& results);

/// Product of direction distributions (independent evidence), renormalized; uniform when empty.
std::array<double, 3> combine_direction(const std::vector<std::array<double, 3>>& probs);

/// The paper's scalar d as the expected value of P(L) 0 + P(S) 0.5 + P(R) 1.
double expected_d(const std::array<double, 3>& p);


}  // namespace trifuse::fusion
