#include "trifuse/fusion/covariance_weighted_fusion.hpp"

#include <algorithm>

#include <Eigen/Dense>

#include "members.hpp"
#include "trifuse/core/config.hpp"

namespace trifuse::fusion {

std::vector<Problem> CovarianceWeightedFusionOptions::validate() const {
  Problems p;
  p.require(members.IsSequence() && members.size() > 0, "members", "must be a non-empty list of {type: ...}");
  p.require(gate_chi2 > 0, "gate_chi2", "must be > 0 (got " + format_number(gate_chi2) + ")");
  return p.take();
}

WeightedPosition combine_information(const std::vector<WeightedPosition>& items) {
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  Eigen::Vector2d vec = Eigen::Vector2d::Zero();
  for (const auto& it : items) {
    const Eigen::Matrix2d Ii = it.covariance_m2.inverse();
    info += Ii;
    vec += Ii * it.position_m;
  }
  WeightedPosition out;
  out.covariance_m2 = info.inverse();
  out.covariance_m2 = 0.5 * (out.covariance_m2 + out.covariance_m2.transpose());
  out.position_m = out.covariance_m2 * vec;
  return out;
}

std::vector<std::size_t> gate_members(const std::vector<WeightedPosition>& items, double gate_chi2) {
  std::vector<std::size_t> keep(items.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i;
  while (keep.size() >= 2) {
    double worst = -1.0;
    std::size_t worst_at = 0;
    for (std::size_t k = 0; k < keep.size(); ++k) {
      std::vector<WeightedPosition> others;
      for (std::size_t j = 0; j < keep.size(); ++j)
        if (j != k) others.push_back(items[keep[j]]);
      const WeightedPosition rest = combine_information(others);
      const WeightedPosition& mine = items[keep[k]];
      const Eigen::Vector2d r = mine.position_m - rest.position_m;
      const double d2 = r.dot((mine.covariance_m2 + rest.covariance_m2).ldlt().solve(r));
      // Ties (two members: the same distance both ways, up to rounding, which differs with the
      // order of the inversions) drop the later one.
      if (d2 >= worst - 1e-9 * std::max(1.0, worst)) {
        worst = d2;
        worst_at = k;
      }
    }
    if (worst <= gate_chi2) break;
    keep.erase(keep.begin() + static_cast<std::ptrdiff_t>(worst_at));
  }
  return keep;
}

CovarianceWeightedFusion::CovarianceWeightedFusion(const EstimatorSpec& spec, CovarianceWeightedFusionOptions options)
    : MemberFusion(spec.name, std::make_unique<Members>(options.members, spec, "members")), options_(std::move(options)) {}

CovarianceWeightedFusion::CovarianceWeightedFusion(const CovarianceWeightedFusion& other, std::unique_ptr<Members> members)
    : MemberFusion(other.name(), std::move(members)), options_(other.options_) {}

std::unique_ptr<Estimator> CovarianceWeightedFusion::clone() const {
  auto m = clone_members();
  return m ? std::unique_ptr<Estimator>(new CovarianceWeightedFusion(*this, std::move(m))) : nullptr;
}

YAML::Node CovarianceWeightedFusion::fitted_config(const std::string& dir) const {
  return fitted_strategy("covariance_weighted", config::to_yaml(options_), "members", false, dir);
}

Estimate CovarianceWeightedFusion::fuse(const Observation& obs) {
  std::vector<std::pair<std::string, Estimate>> all;
  std::vector<WeightedPosition> items;
  std::vector<std::size_t> item_member;
  for (std::size_t i = 0; i < members().size(); ++i) {
    Estimate e = members().estimate(i, obs);
    if (e.valid && !is_finite_spd(e.covariance_m2)) e = Estimate::invalid("covariance is not finite SPD", InvalidReason::kInternalError);
    if (e.valid) {
      items.push_back({e.position_world_m, e.covariance_m2});
      item_member.push_back(i);
    }
    all.emplace_back(members()[i].name(), std::move(e));
  }
  if (items.empty()) return Estimate::invalid("no member is valid (" + invalid_reasons(all) + ")", combined_reason(all));
  const auto keep = gate_members(items, options_.gate_chi2);
  Estimate out;
  std::vector<WeightedPosition> kept;
  std::vector<std::array<double, 3>> dirs;
  const Estimate* sharpest = nullptr;
  for (std::size_t k : keep) {
    kept.push_back(items[k]);
    const Estimate& e = all[item_member[k]].second;
    dirs.push_back(e.direction_prob);
    out.modalities |= e.modalities;
    if (!sharpest || e.covariance_m2.determinant() < sharpest->covariance_m2.determinant()) sharpest = &e;
  }
  const WeightedPosition fused = combine_information(kept);
  out.valid = true;
  out.position_world_m = fused.position_m;
  out.covariance_m2 = fused.covariance_m2;
  out.direction_prob = options_.combine_directions ? combine_direction(dirs) : sharpest->direction_prob;
  out.d = expected_d(out.direction_prob);
  out.heading_rad = sharpest->heading_rad;
  for (const auto& [name, e] : all) out.timings.stages_ms.emplace_back(name, e.timings.total_ms);
  return out;
}

void register_covariance_weighted_fusion(EstimatorRegistry& registry) {
  registry.add("covariance_weighted", "information-form fusion of member positions with Mahalanobis gating",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 auto o = config::load<CovarianceWeightedFusionOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<CovarianceWeightedFusion>(spec, std::move(o));
               },
               [] { return config::to_yaml(CovarianceWeightedFusionOptions{}); });
}

}  // namespace trifuse::fusion
