// GatedFusion: an ordered fallback over member estimators. The first member whose modalities
// the observation carries and whose estimate is valid (with a usable covariance) answers; a
// camera pipeline can fall back to the rangers, then to the wake, as sensors fail.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/fusion/member_fusion.hpp"

namespace trifuse::fusion {

struct GatedFusionOptions {
  YAML::Node members = YAML::Node(YAML::NodeType::Sequence);  ///< [{type, name, ...}], in priority order
  bool require_covariance = true;  ///< skip a valid member whose covariance is not finite SPD

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("members", members, "member estimators in priority order: [{type: ..., name: ...}]");
    v("require_covariance", require_covariance, "skip members whose covariance is not finite SPD");
  }
};

class GatedFusion : public MemberFusion {
 public:
  GatedFusion(const EstimatorSpec& spec, GatedFusionOptions options);
  std::unique_ptr<Estimator> clone() const override;
  /// The options with every member's fitted config in place.
  YAML::Node fitted_config(const std::string& dir) const override;

 protected:
  Estimate fuse(const Observation& obs) override;

 private:
  GatedFusion(const GatedFusion& other, std::unique_ptr<Members> members);
  GatedFusionOptions options_;
};

void register_gated_fusion(EstimatorRegistry& registry);

}  // namespace trifuse::fusion
