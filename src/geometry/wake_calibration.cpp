// WakeFitEstimator::fit: calibrates the still-water noise, the jet constants, the model error,
// the softmax temperature and the covariance scale on the training split.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <ceres/ceres.h>

#include "wake_fit_state.hpp"
#include "trifuse/core/coverage.hpp"
#include "trifuse/core/softmax_temperature.hpp"
#include "wake_solver.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {

namespace {

using wake::kConstCount;

struct TrainingWindow {
  wake::WindowFeatures features;
  Eigen::Vector4d pose;  ///< truth x, y, heading, log thrust 0
  int direction = 1;
};

std::vector<TrainingWindow> collect(const LabelledSource& train, std::size_t ports, const WakeFitOptions& o) {
  std::vector<TrainingWindow> out;
  std::map<std::string, int> seen;
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (!obs.pressure) return;
    if (seen[obs.source]++ % o.calibration_stride != 0) return;
    TrainingWindow w;
    if (!wake::window_features(*obs.pressure, ports, o, w.features).empty()) return;
    w.pose = {truth.x_m, truth.y_m, truth.heading_rad, 0.0};
    w.direction = static_cast<int>(truth.direction);
    out.push_back(std::move(w));
  });
  return out;
}

double truth_cost(const wake::PortGeometry& g, const std::vector<wake::FrameData>& data,
                  const std::vector<TrainingWindow>& windows, const double* c) {
  std::vector<double> r(2 * g.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    wake::frame_residuals(g, wake::jets_for(windows[i].direction), data[i], windows[i].pose.data(), c, r.data());
    for (double v : r) sum += std::min(v * v, 100.0);
  }
  return sum;
}

std::vector<wake::FrameData> frame_data(const std::vector<TrainingWindow>& windows, const WakeFitOptions& o) {
  std::vector<wake::FrameData> data;
  data.reserve(windows.size());
  for (const auto& w : windows) data.push_back(wake::frame_data(w.features, o.noise, o.model_error_fraction));
  return data;
}

// The jet constants by robust least squares over every training window, the pose at the truth.
std::array<double, kConstCount> calibrate_constants(const wake::PortGeometry& g,
                                                    const std::vector<TrainingWindow>& windows,
                                                    const WakeFitOptions& o, std::array<double, kConstCount> c) {
  const auto data = frame_data(windows, o);
  // The strength spans decades: start from the best of a coarse scan.
  double best = std::numeric_limits<double>::infinity(), best_log = c[wake::kLogStrength];
  for (double lg = -7.0; lg <= 0.0; lg += 0.25) {
    c[wake::kLogStrength] = lg;
    const double cost = truth_cost(g, data, windows, c.data());
    if (cost < best) best = cost, best_log = lg;
  }
  c[wake::kLogStrength] = best_log;
  ceres::Problem problem;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<wake::ConstantsCost, ceres::DYNAMIC, kConstCount>(
        new wake::ConstantsCost(&g, wake::jets_for(windows[i].direction), &data[i], windows[i].pose),
        static_cast<int>(2 * g.size()));
    problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), c.data());
  }
  const std::array<std::pair<double, double>, kConstCount> bounds = {{
      {std::log(0.03), std::log(0.6)},   // spread
      {std::log(0.004), std::log(0.1)},  // core radius
      {-9.0, 1.0},                       // strength
      {std::log(0.02), std::log(2.0)},   // turbulence
      {-0.9, 0.9},                       // side coefficient
      {-0.08, 0.08},                     // jet height
      {std::log(0.6), std::log(3.0)},    // turbulence width
      {std::log(0.05), std::log(20.0)},  // turbulence growth length
  }};
  for (int i = 0; i < kConstCount; ++i) {
    c[i] = std::clamp(c[i], bounds[i].first, bounds[i].second);
    problem.SetParameterLowerBound(c.data(), i, bounds[i].first);
    problem.SetParameterUpperBound(c.data(), i, bounds[i].second);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 60;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return c;
}

// Model error per Pa of signal: the residual variance at the truth beyond the still-water noise,
// over the ports that carry a signal.
double calibrate_model_error(const wake::PortGeometry& g, const std::vector<TrainingWindow>& windows,
                             const WakeFitOptions& o, const double* c) {
  const std::size_t n = g.size();
  std::vector<double> mean(n), var(n);
  double excess = 0.0, signal2 = 0.0;
  for (const auto& w : windows) {
    wake::predict(g, wake::jets_for(w.direction), w.pose.data(), c, mean.data(), var.data());
    for (std::size_t k = 0; k < n; ++k) {
      const double m = w.features.mean_pa[k];
      if (m > 4.0 * o.noise.port_mean_sd_pa) {
        const double e = m - mean[k];
        excess += e * e - o.noise.port_mean_sd_pa * o.noise.port_mean_sd_pa;
        signal2 += m * m;
      }
      const double fl = w.features.fluct_pa[k] - o.noise.still_fluct_pa;
      if (fl > 4.0 * o.noise.fluct_sd_pa) {
        const double pred = std::sqrt(o.noise.still_fluct_pa * o.noise.still_fluct_pa + var[k]);
        const double e = w.features.fluct_pa[k] - pred;
        excess += e * e - o.noise.fluct_sd_pa * o.noise.fluct_sd_pa;
        signal2 += fl * fl;
      }
    }
  }
  if (signal2 <= 0) return o.model_error_fraction;
  return std::clamp(std::sqrt(std::max(0.0, excess) / signal2), 0.02, 1.0);
}

// The windows of leaders within `range_m` of the head's centre.
std::vector<TrainingWindow> near_windows(const wake::PortGeometry& g, const std::vector<TrainingWindow>& windows,
                                         double range_m) {
  Eigen::Vector2d head = Eigen::Vector2d::Zero();
  for (const auto& q : g.position_world_m) head += q.head<2>();
  head /= static_cast<double>(g.size());
  std::vector<TrainingWindow> out;
  for (const auto& w : windows)
    if ((w.pose.head<2>() - head).norm() <= range_m) out.push_back(w);
  return out;
}

struct Detected {
  std::array<WakeHypothesisFit, 3> fits;
  Eigen::Vector2d truth;
  int direction;
  double residual_at_best[3];  ///< the jet model's squared normalized residuals at each fit's pose
};

// The softmax temperature that maximizes the likelihood of the true actions.
double calibrate_temperature(const std::vector<Detected>& det, double fallback) {
  std::vector<ScoredDecision> decisions;
  for (const auto& d : det) {
    ScoredDecision s;
    for (const auto& f : d.fits) s.costs.push_back(f.ok ? f.cost : std::numeric_limits<double>::infinity());
    s.truth = d.direction;
    decisions.push_back(std::move(s));
  }
  return fit_softmax_temperature(decisions, fallback);
}

// The factor that puts 95 % of the training truths inside their 95 % ellipse.
double calibrate_covariance_scale(const std::vector<Detected>& det, double temperature, double fallback) {
  std::vector<double> m2;
  for (const auto& d : det) {
    const auto s = wake::combine(d.fits, temperature);
    if (s.best < 0) continue;
    const Eigen::Vector2d e = d.truth - s.mean_m;
    const double v = e.dot(s.covariance_m2.ldlt().solve(e));
    if (std::isfinite(v)) m2.push_back(v);
  }
  if (m2.size() < 10) return fallback;
  return std::clamp(scale_to_cover(std::move(m2)), 1e-3, 1e4);
}

// fit_gate_factor times the 99th percentile of the training windows' residuals at their most
// probable hypothesis (each fitted without its own location); infinity when off or too few.
double calibrate_fit_gate(const std::vector<Detected>& det, const WakeFitOptions& o) {
  if (o.fit_gate_factor <= 0) return std::numeric_limits<double>::infinity();
  std::vector<double> r;
  for (const auto& d : det) {
    const auto s = wake::combine(d.fits, o.temperature);
    if (s.best >= 0 && std::isfinite(d.residual_at_best[s.best])) r.push_back(d.residual_at_best[s.best]);
  }
  if (r.size() < 20) return o.fit_gate_residual;
  std::sort(r.begin(), r.end());
  return o.fit_gate_factor * r[std::min(r.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(r.size())))];
}

// Where the training leaders of each action were when their wake was detected.
void calibrate_priors(const std::vector<TrainingWindow>& windows, const std::vector<bool>& detected,
                      WakeFitOptions& o) {
  for (int h = 0; h < 3; ++h) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sum2 = Eigen::Matrix2d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (!detected[i] || windows[i].direction != h) continue;
      const Eigen::Vector2d p = windows[i].pose.head<2>();
      sum += p, sum2 += p * p.transpose(), ++n;
    }
    if (n < 3) continue;  // keep the broad default
    const Eigen::Vector2d mean = sum / n;
    const Eigen::Matrix2d cov = sum2 / n - mean * mean.transpose();
    WakePositionPrior& prior = o.prior(h);
    prior.mean_m = {mean.x(), mean.y()};
    const double floor2 = o.position_prior_floor_m * o.position_prior_floor_m;
    prior.sd_m = {std::sqrt(cov(0, 0) + floor2), std::sqrt(cov(1, 1) + floor2)};
    prior.correlation = std::clamp(cov(0, 1) / (prior.sd_m[0] * prior.sd_m[1]), -0.95, 0.95);
  }
}

// The median, per port, of what a location's windows read beyond the jet model at the truth's pose.
void location_offsets(const wake::PortGeometry& g, const std::vector<const TrainingWindow*>& at, const double* c,
                      double still_fluct_pa, WakeLocationPrior& lp) {
  const std::size_t n = g.size();
  std::vector<std::vector<double>> mean_resid(n), fluct_resid(n);
  std::vector<double> mean(n), var(n);
  for (const TrainingWindow* w : at) {
    wake::predict(g, wake::jets_for(w->direction), w->pose.data(), c, mean.data(), var.data());
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      mean_resid[k].push_back(w->features.mean_pa[i] - mean[k]);
      fluct_resid[k].push_back(w->features.fluct_pa[i] - std::sqrt(still_fluct_pa * still_fluct_pa + var[k]));
    }
  }
  lp.mean_offset_pa.clear();
  lp.fluct_offset_pa.clear();
  for (std::size_t k = 0; k < n; ++k) {
    lp.mean_offset_pa.push_back(wake::median(mean_resid[k]));
    lp.fluct_offset_pa.push_back(wake::median(fluct_resid[k]));
  }
}

// One mixture component per (action, training location) whose wake was detected in at least 3
// windows: the location's mean (and spread, floored), weighted by its share of the action's
// windows, and with location_offsets its pattern beyond the jet model.
void calibrate_location_priors(const wake::PortGeometry& g, const std::vector<TrainingWindow>& windows,
                               const std::vector<bool>& detected, WakeFitOptions& o) {
  o.location_priors.clear();
  if (!o.location_mixture) return;
  std::map<std::tuple<int, long, long>, std::vector<const TrainingWindow*>> at;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (!detected[i]) continue;
    const Eigen::Vector2d p = windows[i].pose.head<2>();
    at[{windows[i].direction, std::lround(p.x() / 0.01), std::lround(p.y() / 0.01)}].push_back(&windows[i]);
  }
  std::array<double, 3> total = {0.0, 0.0, 0.0};
  for (const auto& [key, group] : at)
    if (group.size() >= 3) total[static_cast<std::size_t>(std::get<0>(key))] += static_cast<double>(group.size());
  const double floor2 = o.location_prior_floor_m * o.location_prior_floor_m;
  const auto c = wake::pack(o.jet);
  for (const auto& [key, group] : at) {
    if (group.size() < 3) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const TrainingWindow* w : group) mean += w->pose.head<2>();
    mean /= static_cast<double>(group.size());
    Eigen::Vector2d var = Eigen::Vector2d::Zero();
    for (const TrainingWindow* w : group) var += (w->pose.head<2>() - mean).cwiseAbs2();
    var /= static_cast<double>(group.size());
    WakeLocationPrior lp;
    lp.direction = std::get<0>(key);
    lp.position.mean_m = {mean.x(), mean.y()};
    lp.position.sd_m = {std::sqrt(var.x() + floor2), std::sqrt(var.y() + floor2)};
    lp.weight = static_cast<double>(group.size()) / total[static_cast<std::size_t>(lp.direction)];
    if (o.location_offsets) location_offsets(g, group, c.data(), o.noise.still_fluct_pa, lp);
    o.location_priors.push_back(lp);
  }
}

// The options with the location components at `xy` (within 1 cm) removed, the remaining
// components of each action reweighted to sum to what they did.
WakeFitOptions without_location(const WakeFitOptions& o, const Eigen::Vector2d& xy) {
  WakeFitOptions out = o;
  out.location_priors.clear();
  std::array<double, 3> kept = {0.0, 0.0, 0.0}, all = {0.0, 0.0, 0.0};
  for (const auto& lp : o.location_priors) {
    const auto d = static_cast<std::size_t>(lp.direction);
    all[d] += lp.weight;
    if (std::hypot(lp.position.mean_m[0] - xy.x(), lp.position.mean_m[1] - xy.y()) < 0.01) continue;
    kept[d] += lp.weight;
    out.location_priors.push_back(lp);
  }
  for (auto& lp : out.location_priors) {
    const auto d = static_cast<std::size_t>(lp.direction);
    lp.weight *= all[d] / kept[d];  // kept[d] > 0: lp itself was kept
  }
  return out;
}

}  // namespace

void WakeFitEstimator::fit(const LabelledSource& train) {
  if (!options_.calibrate) return;
  const wake::PortGeometry& g = geometry_->ports;
  const auto windows = collect(train, g.size(), options_);
  if (windows.size() < 8) return;  // too little data: keep the options' values
  std::vector<wake::WindowFeatures> features;
  for (const auto& w : windows) features.push_back(w.features);
  WakeFitOptions o = options_;
  o.noise = wake::robust_noise(features);
  auto c = wake::pack(o.jet);
  const auto near = near_windows(g, windows, o.jet_calibration_range_m);
  for (int round = 0; round < 2; ++round) {
    c = calibrate_constants(g, near.size() >= 8 ? near : windows, o, c);
    o.model_error_fraction = calibrate_model_error(g, near.size() >= 8 ? near : windows, o, c.data());
  }
  o.jet = wake::unpack(c.data());
  // Run the detector, at the calibration's false-alarm rate, and the hypothesis fits on the
  // training windows that pass it.
  const double threshold = wake::calibration_threshold(o);
  std::vector<bool> detected;
  for (const auto& w : windows)
    detected.push_back(wake::detection_statistic(w.features, o.noise, o.detection_variance) >= threshold);
  calibrate_priors(windows, detected, o);
  calibrate_location_priors(g, windows, detected, o);
  std::vector<Detected> det;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (!detected[i]) continue;
    const auto& w = windows[i];
    const auto data = wake::frame_data(w.features, o.noise, o.model_error_fraction);
    Detected d;
    // Each window is fitted without its own location's components: the temperature and the
    // covariance scale must hold where a leader stands anew, not only where it was learned.
    const WakeFitOptions held_out = without_location(o, w.pose.head<2>());
    for (int h = 0; h < 3; ++h) {
      d.fits[h] = wake::fit_hypothesis(g, data, c.data(), h, held_out);
      d.residual_at_best[h] = d.fits[h].ok ? wake::fit_residual(g, data, c.data(), h, d.fits[h]) : NAN;
    }
    d.truth = w.pose.head<2>();
    d.direction = w.direction;
    det.push_back(d);
  }
  o.temperature = calibrate_temperature(det, o.temperature);
  o.covariance_scale = calibrate_covariance_scale(det, o.temperature, o.covariance_scale);
  o.fit_gate_residual = calibrate_fit_gate(det, o);
  options_ = o;
}

}  // namespace trifuse::geometry
