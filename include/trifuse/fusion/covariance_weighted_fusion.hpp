// CovarianceWeightedFusion: the information-form combination of the members' positions,
// x = (sum C_i^-1)^-1 sum C_i^-1 x_i, after Mahalanobis gating of members that disagree with the
// others. Direction probabilities are combined as independent evidence (their product).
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

struct CovarianceWeightedFusionOptions {
  YAML::Node members = YAML::Node(YAML::NodeType::Sequence);  ///< [{type, name, ...}]; order breaks ties
  /// A member whose position is this far (Mahalanobis^2, 2 dof) from the fusion of the others is
  /// left out. 9.21 is the chi-square 99 % point.
  double gate_chi2 = 9.21;
  bool combine_directions = true;  ///< false: directions of the most precise member only

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("members", members, "member estimators: [{type: ..., name: ...}]; earlier wins a two-way disagreement");
    v("gate_chi2", gate_chi2, "Mahalanobis^2 gate of a member against the fusion of the others (2 dof)");
    v("combine_directions", combine_directions, "multiply the members' direction probabilities");
  }
};

/// One member's position for the combination.
struct WeightedPosition {
  Eigen::Vector2d position_m;
  Eigen::Matrix2d covariance_m2;
};

/// Information-form fusion of `items` (at least one, each covariance SPD).
WeightedPosition combine_information(const std::vector<WeightedPosition>& items);
/// The indices of `items` that survive gating: repeatedly drop the member farthest (leave-one-out
/// Mahalanobis^2 above `gate_chi2`) from the others; of two that disagree, the first is kept.
std::vector<std::size_t> gate_members(const std::vector<WeightedPosition>& items, double gate_chi2);

class CovarianceWeightedFusion : public MemberFusion {
 public:
  CovarianceWeightedFusion(const EstimatorSpec& spec, CovarianceWeightedFusionOptions options);
  std::unique_ptr<Estimator> clone() const override;
  /// The options with every member's fitted config in place.
  YAML::Node fitted_config(const std::string& dir) const override;

 protected:
  Estimate fuse(const Observation& obs) override;

 private:
  CovarianceWeightedFusion(const CovarianceWeightedFusion& other, std::unique_ptr<Members> members);
  CovarianceWeightedFusionOptions options_;
};

void register_covariance_weighted_fusion(EstimatorRegistry& registry);

}  // namespace trifuse::fusion
