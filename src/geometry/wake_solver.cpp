#include "wake_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "trifuse/core/position_mixture.hpp"
#include "trifuse/core/softmax_temperature.hpp"

namespace trifuse::geometry::wake {

namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

std::array<double, kConstCount> pack(const WakeJetConstants& c) {
  std::array<double, kConstCount> p{};
  p[kLogSpread] = std::log(c.spread_rate);
  p[kLogCoreRadius] = std::log(c.core_radius_m);
  p[kLogStrength] = std::log(c.strength_m2_per_s);
  p[kLogTurbulence] = std::log(c.turbulence_intensity);
  p[kSideCoefficient] = c.side_coefficient;
  p[kJetHeight] = c.jet_height_m;
  p[kLogTurbulenceWidth] = std::log(c.turbulence_width_ratio);
  p[kLogTurbulenceGrowth] = std::log(c.turbulence_growth_m);
  return p;
}

WakeJetConstants unpack(const double* p) {
  WakeJetConstants c;
  c.spread_rate = std::exp(p[kLogSpread]);
  c.core_radius_m = std::exp(p[kLogCoreRadius]);
  c.strength_m2_per_s = std::exp(p[kLogStrength]);
  c.turbulence_intensity = std::exp(p[kLogTurbulence]);
  c.side_coefficient = p[kSideCoefficient];
  c.jet_height_m = p[kJetHeight];
  c.turbulence_width_ratio = std::exp(p[kLogTurbulenceWidth]);
  c.turbulence_growth_m = std::exp(p[kLogTurbulenceGrowth]);
  return c;
}

PortGeometry port_geometry(const SensorRig& rig, const WakeFitOptions& o) {
  PortGeometry g;
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  for (const auto& port : rig.pressure_ports) {
    g.position_world_m.push_back(T * port.position_head_m);
    g.facing_world.push_back((T.linear() * port.facing_head).normalized());
  }
  g.head_z_m = T.translation().z();
  g.half_spacing_m = 0.5 * o.thruster_spacing_m;
  g.rho_kg_m3 = o.water_density_kg_m3;
  return g;
}

FrameData frame_data(const WindowFeatures& f, const WakeNoise& noise, double model_error_fraction) {
  FrameData d;
  d.mean_pa = f.mean_pa;
  d.fluct_pa = f.fluct_pa;
  d.still_fluct_pa = noise.still_fluct_pa;
  const Eigen::ArrayXd signal_mean = f.mean_pa.array().max(0.0);
  const Eigen::ArrayXd signal_fluct = (f.fluct_pa.array() - noise.still_fluct_pa).max(0.0);
  const double k2 = model_error_fraction * model_error_fraction;
  d.mean_sd_pa = (noise.port_mean_sd_pa * noise.port_mean_sd_pa + k2 * signal_mean.square()).sqrt().matrix();
  d.fluct_sd_pa = (noise.fluct_sd_pa * noise.fluct_sd_pa + k2 * signal_fluct.square()).sqrt().matrix();
  return d;
}

double hypothesis_heading_rad(int direction, const WakeFitOptions& o) {
  return (direction == 0 ? 1.0 : direction == 2 ? -1.0 : 0.0) * o.turn_heading_deg * kDeg;
}

namespace {

PositionPrior position_prior(const WakePositionPrior& p) {
  Eigen::Matrix2d cov;
  const double c = p.correlation * p.sd_m[0] * p.sd_m[1];
  cov << p.sd_m[0] * p.sd_m[0], c, c, p.sd_m[1] * p.sd_m[1];
  return PositionPrior({p.mean_m[0], p.mean_m[1]}, cov);
}

// 0.5 log det of the prior covariance: the prior's normalisation, which the hypotheses' costs
// must carry to compare as posteriors.
double prior_log_norm(const WakePositionPrior& p) {
  return std::log(p.sd_m[0] * p.sd_m[1]) + 0.5 * std::log(1.0 - p.correlation * p.correlation);
}

double prior_cost(const PositionPrior& prior, const double* p) {
  double r[2];
  prior(p, r);
  return 0.5 * (r[0] * r[0] + r[1] * r[1]);
}

double frame_cost(const PortGeometry& g, const JetSet& jets, const FrameData& f, const double* p,
                  const double* c) {
  std::vector<double> r(2 * g.size());
  frame_residuals(g, jets, f, p, c, r.data());
  double s = 0.0;
  for (double v : r) s += v * v;
  return 0.5 * s;
}

struct Start {
  double cost;
  std::array<double, kPoseCount> pose;
};

// Leader positions whose jets pass near the head: for each range y and each pushing thruster,
// the x that puts that jet's axis through the head, and a few offsets around it.
std::vector<Start> coarse_starts(const PortGeometry& g, const JetSet& jets, const FrameData& f, const double* c,
                                 double heading, const PositionPrior& prior, const WakeFitOptions& o,
                                 double y_lo, double y_hi) {
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  for (const auto& q : g.position_world_m) head += q;
  head /= static_cast<double>(g.size());
  const double ch = std::cos(heading), sh = std::sin(heading), tn = std::tan(heading);
  std::vector<Start> starts;
  for (double y = y_lo; y <= y_hi + 1e-9; y += (y < 1.2 ? 0.05 : 0.1)) {
    for (int side : {-1, 1}) {
      if ((side < 0 && !jets.left) || (side > 0 && !jets.right)) continue;
      const double ty = y + side * g.half_spacing_m * sh;
      const double x_hit = head.x() - (ty - head.y()) * tn - side * g.half_spacing_m * ch;
      for (double dx : {-0.05, -0.025, 0.0, 0.025, 0.05}) {
        const double x = std::clamp(x_hit + dx, o.search_x_m[0], o.search_x_m[1]);
        const std::array<double, kPoseCount> p = {x, y, heading, 0.0};
        starts.push_back({frame_cost(g, jets, f, p.data(), c) + prior_cost(prior, p.data()), p});
      }
    }
  }
  std::sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
  std::vector<Start> picked;
  for (const auto& s : starts) {
    bool distinct = true;
    for (const auto& q : picked)
      if (std::hypot(s.pose[0] - q.pose[0], s.pose[1] - q.pose[1]) < 0.08) distinct = false;
    if (distinct) picked.push_back(s);
    if (static_cast<int>(picked.size()) == o.starts_per_hypothesis) break;
  }
  return picked;
}

struct Refined {
  bool ok = false;
  double cost = std::numeric_limits<double>::infinity();
  std::array<double, kPoseCount> pose{};
};

void add_blocks(ceres::Problem& problem, const PortGeometry& g, const JetSet& jets, const FrameData& f,
                const double* c, double heading, const PositionPrior& prior, const WakeFitOptions& o, double* p) {
  auto* data = new ceres::AutoDiffCostFunction<PoseCost, ceres::DYNAMIC, kPoseCount>(
      new PoseCost(&g, jets, &f, c), static_cast<int>(2 * g.size()));
  problem.AddResidualBlock(data, nullptr, p);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScalarPrior, 1, kPoseCount>(
                               new ScalarPrior(2, heading, o.heading_prior_sd_deg * kDeg)),
                           nullptr, p);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScalarPrior, 1, kPoseCount>(
                               new ScalarPrior(3, 0.0, o.thrust_prior_sd)),
                           nullptr, p);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PositionPrior, 2, kPoseCount>(new PositionPrior(prior)),
                           nullptr, p);
  problem.SetParameterLowerBound(p, 0, o.search_x_m[0]);
  problem.SetParameterUpperBound(p, 0, o.search_x_m[1]);
  problem.SetParameterLowerBound(p, 1, o.search_y_m[0]);
  problem.SetParameterUpperBound(p, 1, o.search_y_m[1]);
  const double dh = 4.0 * o.heading_prior_sd_deg * kDeg;
  problem.SetParameterLowerBound(p, 2, heading - dh);
  problem.SetParameterUpperBound(p, 2, heading + dh);
  problem.SetParameterLowerBound(p, 3, -4.0 * o.thrust_prior_sd);
  problem.SetParameterUpperBound(p, 3, 4.0 * o.thrust_prior_sd);
}

ceres::Solver::Options solver_options(const WakeFitOptions& o) {
  ceres::Solver::Options s;
  s.linear_solver_type = ceres::DENSE_QR;
  s.max_num_iterations = o.max_iterations;
  s.logging_type = ceres::SILENT;
  s.minimizer_progress_to_stdout = false;
  s.num_threads = 1;
  s.function_tolerance = 1e-8;
  s.parameter_tolerance = 1e-8;
  return s;
}

// One hypothesis under one Gaussian position prior; the cost carries the prior's normalisation.
// The coarse starts of one hypothesis under one Gaussian position prior (their costs include the prior's).
std::vector<Start> starts_with_prior(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                                     const WakePositionPrior& position, const WakeFitOptions& o) {
  // Ranges beyond 4 SD of the prior would not win: a narrow (location) prior searches only near it.
  const double y_lo = std::max(o.search_y_m[0], position.mean_m[1] - 4.0 * position.sd_m[1]);
  const double y_hi = std::min(o.search_y_m[1], position.mean_m[1] + 4.0 * position.sd_m[1]);
  return coarse_starts(g, jets_for(direction), f, c, hypothesis_heading_rad(direction, o), position_prior(position), o,
                       y_lo, y_hi);
}

// One hypothesis under one Gaussian position prior, refined from `starts`, without the
// covariance; the cost carries the prior's normalisation. ok when a start converged.
WakeHypothesisFit solve_with_prior(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                                   const WakePositionPrior& position, const WakeFitOptions& o,
                                   const std::vector<Start>& starts) {
  WakeHypothesisFit out;
  const JetSet jets = jets_for(direction);
  const double heading = hypothesis_heading_rad(direction, o);
  const PositionPrior prior = position_prior(position);
  std::array<double, kPoseCount> best_pose{};
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    std::array<double, kPoseCount> p = s.pose;
    ceres::Problem problem;
    add_blocks(problem, g, jets, f, c, heading, prior, o, p.data());
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(o), &problem, &summary);
    if (!summary.IsSolutionUsable() || !std::isfinite(summary.final_cost)) continue;
    if (summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      best_pose = p;
    }
  }
  if (!std::isfinite(best_cost)) return out;
  out.ok = true;
  out.cost = best_cost + prior_log_norm(position);
  out.pose = best_pose;
  return out;
}

// The covariance of a solved fit at its optimum, from the same cost; false (and the fit not ok)
// when it cannot be computed.
bool add_covariance(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                    const WakePositionPrior& position, const WakeFitOptions& o, WakeHypothesisFit& fit) {
  const JetSet jets = jets_for(direction);
  const double heading = hypothesis_heading_rad(direction, o);
  const PositionPrior prior = position_prior(position);
  std::array<double, kPoseCount> p = fit.pose;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  add_blocks(problem, g, jets, f, c, heading, prior, o, p.data());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{p.data(), p.data()}};
  Eigen::Matrix<double, kPoseCount, kPoseCount, Eigen::RowMajor> cov;
  fit.ok = covariance.Compute(blocks, &problem) && covariance.GetCovarianceBlock(p.data(), p.data(), cov.data()) &&
           cov.allFinite();
  if (fit.ok) fit.covariance_m2 = cov.topLeftCorner<2, 2>();
  return fit.ok;
}

WakeHypothesisFit fit_with_prior(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                                 const WakePositionPrior& position, const WakeFitOptions& o) {
  WakeHypothesisFit fit = solve_with_prior(g, f, c, direction, position, o, starts_with_prior(g, f, c, direction, position, o));
  if (fit.ok) add_covariance(g, f, c, direction, position, o, fit);
  return fit;
}

}  // namespace

namespace {

// One component of a hypothesis' mixture prior: its position prior, its weight, and the data
// with its offsets taken off (its model is the jet's prediction plus them).
struct Component {
  const WakePositionPrior* prior;
  double weight;
  FrameData data;
};

std::vector<Component> mixture_components(const FrameData& f, int direction, const WakeFitOptions& o) {
  std::vector<Component> out;
  for (const auto& lp : o.location_priors) {
    if (lp.direction != direction) continue;
    Component k{&lp.position, (1.0 - o.novel_location_weight) * lp.weight, f};
    if (lp.mean_offset_pa.size() == static_cast<std::size_t>(f.mean_pa.size())) {
      k.data.mean_pa -= Eigen::Map<const Eigen::VectorXd>(lp.mean_offset_pa.data(), f.mean_pa.size());
      k.data.fluct_pa -= Eigen::Map<const Eigen::VectorXd>(lp.fluct_offset_pa.data(), f.fluct_pa.size());
    }
    out.push_back(std::move(k));
  }
  if (!out.empty() && o.novel_location_weight > 0) out.push_back(Component{&o.prior(direction), o.novel_location_weight, f});
  return out;
}

// The mixture: one fit per component; the hypothesis' cost is -log of the evidence summed over
// the components (each weighted), its position their posterior mixture. Only the components that
// carry weight get a covariance. A component whose best coarse start scores more than
// component_prune_cost above the best coarse start of all is not refined (its weight would be
// below e^-cost unless Ceres gained more).
WakeHypothesisFit fit_mixture(const PortGeometry& g, const std::vector<Component>& components, const double* c,
                              int direction, const WakeFitOptions& o) {
  const std::size_t n = components.size();
  std::vector<std::vector<Start>> starts;
  std::vector<double> start_cost(n, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < n; ++k) {
    const Component& m = components[k];
    starts.push_back(starts_with_prior(g, m.data, c, direction, *m.prior, o));
    if (!starts.back().empty()) start_cost[k] = starts.back().front().cost + prior_log_norm(*m.prior) - std::log(m.weight);
  }
  const double best_start = *std::min_element(start_cost.begin(), start_cost.end());
  std::vector<WakeHypothesisFit> fits(n);
  std::vector<double> costs(n, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < n; ++k) {
    if (!(start_cost[k] <= best_start + o.component_prune_cost)) continue;
    fits[k] = solve_with_prior(g, components[k].data, c, direction, *components[k].prior, o, starts[k]);
    if (fits[k].ok) costs[k] = fits[k].cost - std::log(components[k].weight);
  }
  WakeHypothesisFit out;
  const double c0 = *std::min_element(costs.begin(), costs.end());
  if (!std::isfinite(c0)) return out;
  double evidence = 0.0;
  for (double ck : costs)
    if (std::isfinite(ck)) evidence += std::exp(-(ck - c0));
  out.cost = c0 - std::log(evidence);
  std::vector<double> w = softmax_of_costs(costs, 1.0);
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k] < 1e-4 || !add_covariance(g, components[k].data, c, direction, *components[k].prior, o, fits[k])) w[k] = 0.0;
    sum += w[k];
  }
  if (!(sum > 0)) return out;
  for (double& v : w) v /= sum;
  out.ok = true;
  out.pose = fits[static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin())].pose;
  Eigen::Vector2d mean;
  moment_match(n, w.data(), [&](std::size_t k) { return Eigen::Vector2d(fits[k].pose[0], fits[k].pose[1]); },
               [&](std::size_t k) { return fits[k].covariance_m2; }, mean, out.covariance_m2);
  out.pose[0] = mean.x();
  out.pose[1] = mean.y();
  return out;
}

}  // namespace

WakeHypothesisFit fit_hypothesis(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                                 const WakeFitOptions& o) {
  const std::vector<Component> components = mixture_components(f, direction, o);
  if (components.empty()) return fit_with_prior(g, f, c, direction, o.prior(direction), o);
  return fit_mixture(g, components, c, direction, o);
}

double fit_residual(const PortGeometry& g, const FrameData& f, const double* c, int direction,
                    const WakeHypothesisFit& fit) {
  std::vector<double> r(2 * g.size());
  frame_residuals(g, jets_for(direction), f, fit.pose.data(), c, r.data());
  double s = 0.0;
  for (double v : r) s += v * v;
  return s;
}

std::array<double, 3> cost_probabilities(const std::array<double, 3>& costs, const std::array<bool, 3>& ok,
                                         double temperature) {
  std::vector<double> c(3);
  for (int h = 0; h < 3; ++h) c[h] = ok[h] ? costs[h] : std::numeric_limits<double>::infinity();
  const auto p = softmax_of_costs(c, temperature);
  return {p[0], p[1], p[2]};
}

WakeSolution combine(const std::array<WakeHypothesisFit, 3>& fits, double temperature) {
  WakeSolution s;
  s.fits = fits;
  std::array<double, 3> costs{};
  std::array<bool, 3> ok{};
  for (int h = 0; h < 3; ++h) {
    costs[h] = fits[h].cost;
    ok[h] = fits[h].ok;
  }
  if (!ok[0] && !ok[1] && !ok[2]) return s;
  s.prob = cost_probabilities(costs, ok, temperature);
  s.best = static_cast<int>(std::max_element(s.prob.begin(), s.prob.end()) - s.prob.begin());
  // prob is 0 where !ok
  moment_match(fits.size(), s.prob.data(), [&](std::size_t k) { return Eigen::Vector2d(fits[k].pose[0], fits[k].pose[1]); },
               [&](std::size_t k) { return fits[k].covariance_m2; }, s.mean_m, s.covariance_m2);
  return s;
}

}  // namespace trifuse::geometry::wake
