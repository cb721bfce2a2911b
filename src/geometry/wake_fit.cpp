#include "trifuse/geometry/wake_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include <Eigen/Eigenvalues>

#include "wake_fit_state.hpp"
#include "wake_solver.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::geometry {

namespace {

void positive(Problems& p, double v, const std::string& key) {
  p.require(std::isfinite(v) && v > 0, key, "must be > 0 (got " + format_number(v) + ")");
}

void range(Problems& p, const std::array<double, 2>& r, const std::string& key) {
  p.require(std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] < r[1], key,
            "must be [low, high] with low < high (got [" + format_number(r[0]) + ", " + format_number(r[1]) + "])");
}

}  // namespace

std::vector<Problem> WakeJetConstants::validate() const {
  Problems p;
  positive(p, spread_rate, "spread_rate");
  positive(p, core_radius_m, "core_radius_m");
  positive(p, strength_m2_per_s, "strength_m2_per_s");
  positive(p, turbulence_intensity, "turbulence_intensity");
  positive(p, turbulence_width_ratio, "turbulence_width_ratio");
  positive(p, turbulence_growth_m, "turbulence_growth_m");
  p.require(std::isfinite(side_coefficient) && side_coefficient > -1 && side_coefficient < 1, "side_coefficient",
            "must be in (-1, 1) (got " + format_number(side_coefficient) + ")");
  p.require(std::isfinite(jet_height_m) && std::abs(jet_height_m) < 0.5, "jet_height_m",
            "must be in (-0.5, 0.5) m (got " + format_number(jet_height_m) + ")");
  return p.take();
}

std::vector<Problem> WakeNoise::validate() const {
  Problems p;
  positive(p, port_mean_sd_pa, "port_mean_sd_pa");
  positive(p, ports_mean_sd_pa, "ports_mean_sd_pa");
  positive(p, still_fluct_pa, "still_fluct_pa");
  positive(p, fluct_sd_pa, "fluct_sd_pa");
  positive(p, ports_fluct2_pa2, "ports_fluct2_pa2");
  positive(p, ports_fluct2_sd_pa2, "ports_fluct2_sd_pa2");
  positive(p, ports_var_pa2, "ports_var_pa2");
  positive(p, ports_var_sd_pa2, "ports_var_sd_pa2");
  return p.take();
}

std::vector<Problem> WakePositionPrior::validate() const {
  Problems p;
  p.require(std::isfinite(mean_m[0]) && std::isfinite(mean_m[1]), "mean_m", "must be finite");
  p.require(std::isfinite(sd_m[0]) && sd_m[0] > 0 && std::isfinite(sd_m[1]) && sd_m[1] > 0, "sd_m",
            "must be > 0 (got [" + format_number(sd_m[0]) + ", " + format_number(sd_m[1]) + "])");
  p.require(std::isfinite(correlation) && std::abs(correlation) < 1, "correlation",
            "must be in (-1, 1) (got " + format_number(correlation) + ")");
  return p.take();
}

std::vector<Problem> WakeLocationPrior::validate() const {
  Problems p;
  p.require(direction >= 0 && direction <= 2, "direction", "must be 0 (L), 1 (S) or 2 (R) (got " + std::to_string(direction) + ")");
  p.nested("position", position.validate());
  p.require(std::isfinite(weight) && weight > 0 && weight <= 1, "weight", "must be in (0, 1] (got " + format_number(weight) + ")");
  for (const auto& [key, offsets] : {std::pair{"mean_offset_pa", &mean_offset_pa}, std::pair{"fluct_offset_pa", &fluct_offset_pa}})
    p.require(std::all_of(offsets->begin(), offsets->end(), [](double x) { return std::isfinite(x); }), key,
              "must be finite");
  p.require(mean_offset_pa.size() == fluct_offset_pa.size(), "fluct_offset_pa",
            "must have as many ports as mean_offset_pa (" + std::to_string(mean_offset_pa.size()) + ")");
  return p.take();
}

std::vector<Problem> WakeFitOptions::validate() const {
  Problems p;
  for (std::size_t i = 0; i < location_priors.size(); ++i)
    p.nested("location_priors[" + std::to_string(i) + "]", location_priors[i].validate());
  positive(p, location_prior_floor_m, "location_prior_floor_m");
  p.require(std::isfinite(novel_location_weight) && novel_location_weight >= 0 && novel_location_weight < 1,
            "novel_location_weight", "must be in [0, 1) (got " + format_number(novel_location_weight) + ")");
  p.require(!std::isnan(component_prune_cost) && component_prune_cost >= 0, "component_prune_cost",
            "must be >= 0 (inf: refine every component) (got " + format_number(component_prune_cost) + ")");
  p.nested("prior_left", prior_left.validate());
  p.nested("prior_straight", prior_straight.validate());
  p.nested("prior_right", prior_right.validate());
  positive(p, position_prior_floor_m, "position_prior_floor_m");
  p.nested("jet", jet.validate());
  p.nested("noise", noise.validate());
  positive(p, thruster_spacing_m, "thruster_spacing_m");
  positive(p, water_density_kg_m3, "water_density_kg_m3");
  p.require(std::isfinite(turn_heading_deg) && turn_heading_deg > 0 && turn_heading_deg < 90, "turn_heading_deg",
            "must be in (0, 90) deg (got " + format_number(turn_heading_deg) + ")");
  positive(p, heading_prior_sd_deg, "heading_prior_sd_deg");
  positive(p, thrust_prior_sd, "thrust_prior_sd");
  range(p, search_x_m, "search_x_m");
  range(p, search_y_m, "search_y_m");
  p.require(min_samples >= 4, "min_samples", "must be >= 4 (got " + std::to_string(min_samples) + ")");
  p.require(max_plausible_pa > 0, "max_plausible_pa", "must be > 0 (got " + format_number(max_plausible_pa) + ")");
  p.require(stuck_run_samples == 0 || stuck_run_samples >= 2, "stuck_run_samples", "must be 0 (off) or >= 2");
  p.require(std::isfinite(detection_false_alarm) && detection_false_alarm > 0 && detection_false_alarm < 0.5,
            "detection_false_alarm", "must be in (0, 0.5) (got " + format_number(detection_false_alarm) + ")");
  p.require(std::isfinite(calibration_false_alarm) && calibration_false_alarm > 0 && calibration_false_alarm < 0.5,
            "calibration_false_alarm", "must be in (0, 0.5) (got " + format_number(calibration_false_alarm) + ")");
  p.require(std::isfinite(model_error_fraction) && model_error_fraction >= 0, "model_error_fraction",
            "must be >= 0 (got " + format_number(model_error_fraction) + ")");
  positive(p, temperature, "temperature");
  p.require(std::isfinite(fit_gate_factor) && fit_gate_factor >= 0, "fit_gate_factor",
            "must be >= 0 (0: off) (got " + format_number(fit_gate_factor) + ")");
  p.require(!std::isnan(fit_gate_residual) && fit_gate_residual > 0, "fit_gate_residual",
            "must be > 0 (inf: no bound) (got " + format_number(fit_gate_residual) + ")");
  positive(p, covariance_scale, "covariance_scale");
  p.require(max_iterations >= 1, "max_iterations", "must be >= 1 (got " + std::to_string(max_iterations) + ")");
  p.require(starts_per_hypothesis >= 1 && starts_per_hypothesis <= 8, "starts_per_hypothesis",
            "must be in [1, 8] (got " + std::to_string(starts_per_hypothesis) + ")");
  positive(p, jet_calibration_range_m, "jet_calibration_range_m");
  p.require(calibration_stride >= 1, "calibration_stride",
            "must be >= 1 (got " + std::to_string(calibration_stride) + ")");
  return p.take();
}

WakeFitEstimator::WakeFitEstimator(std::string name, WakeFitOptions options, const SensorRig& rig)
    : name_(std::move(name)), options_(std::move(options)) {
  const auto problems = options_.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back(p.to_string());
    throw ConfigError(lines);
  }
  if (rig.pressure_ports.empty()) throw ConfigError({"wake_fit: the rig has no pressure ports"});
  if (rig.pressure_ports.size() > 64) throw ConfigError({"wake_fit: the rig has more than 64 pressure ports"});
  for (std::size_t i = 0; i < options_.location_priors.size(); ++i) {
    const auto n = options_.location_priors[i].mean_offset_pa.size();
    if (n != 0 && n != rig.pressure_ports.size())
      throw ConfigError({"wake_fit: location_priors[" + std::to_string(i) + "]: " + std::to_string(n) +
                         " port offsets for a rig of " + std::to_string(rig.pressure_ports.size()) + " ports"});
  }
  auto g = std::make_shared<Geometry>();
  g->ports = wake::port_geometry(rig, options_);
  g->detection_threshold = wake::detection_threshold(options_);
  geometry_ = std::move(g);
}

std::unique_ptr<Estimator> WakeFitEstimator::clone() const { return std::make_unique<WakeFitEstimator>(*this); }

YAML::Node WakeFitEstimator::fitted_config(const std::string& /*dir*/) const {
  WakeFitOptions o = options_;
  o.calibrate = false;  // every value fit() sets is an option
  return estimator_config("wake_fit", name(), config::to_yaml(o));
}

double WakeFitEstimator::detection_statistic(const PressureWindow& window) const {
  wake::WindowFeatures f;
  if (!wake::window_features(window, geometry_->ports.size(), options_, f).empty())
    return std::numeric_limits<double>::quiet_NaN();
  return wake::detection_statistic(f, options_.noise, options_.detection_variance);
}

double WakeFitEstimator::detection_threshold() const { return geometry_->detection_threshold; }

WakeHypothesisFit WakeFitEstimator::fit_hypothesis(const PressureWindow& window, int direction) const {
  wake::WindowFeatures f;
  if (!wake::window_features(window, geometry_->ports.size(), options_, f).empty()) return {};
  const auto data = wake::frame_data(f, options_.noise, options_.model_error_fraction);
  const auto c = wake::pack(options_.jet);
  return wake::fit_hypothesis(geometry_->ports, data, c.data(), direction, options_);
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Estimate WakeFitEstimator::estimate_impl(const Observation& obs) {
  const auto t0 = std::chrono::steady_clock::now();
  wake::WindowFeatures f;
  const std::string why = wake::window_features(*obs.pressure, geometry_->ports.size(), options_, f);
  if (!why.empty()) return Estimate::invalid(why, InvalidReason::kBadInput);
  const double stat = wake::detection_statistic(f, options_.noise, options_.detection_variance);
  const double threshold = detection_threshold();
  if (!(stat >= threshold)) {
    std::ostringstream s;
    s.precision(3);
    s << "no wake above the still-water noise (detection " << stat << " < " << threshold << ")";
    return Estimate::invalid(s.str());
  }
  const auto t_detect = ms_since(t0);
  const auto data = wake::frame_data(f, options_.noise, options_.model_error_fraction);
  const auto c = wake::pack(options_.jet);
  std::array<WakeHypothesisFit, 3> fits;
  for (int h = 0; h < 3; ++h) fits[h] = wake::fit_hypothesis(geometry_->ports, data, c.data(), h, options_);
  const auto sol = wake::combine(fits, options_.temperature);
  if (sol.best < 0) return Estimate::invalid("wake detected but no hypothesis could be fitted");
  const double residual = options_.fit_gate_factor > 0
                              ? wake::fit_residual(geometry_->ports, data, c.data(), sol.best, sol.fits[sol.best])
                              : 0.0;
  if (!(residual <= options_.fit_gate_residual)) {
    std::ostringstream s;
    s.precision(3);
    s << "the window does not fit a wake the model knows (residual " << residual << " > " << options_.fit_gate_residual
      << "): a current or another disturbance";
    return Estimate::invalid(s.str());
  }
  Estimate e;
  e.covariance_m2 = options_.covariance_scale * sol.covariance_m2;
  e.covariance_m2(1, 0) = e.covariance_m2(0, 1);
  if (!is_finite_spd(e.covariance_m2))
    return Estimate::invalid("wake fit covariance is not positive definite");
  e.valid = true;
  e.position_world_m = sol.mean_m;
  e.direction_prob = sol.prob;
  // d is the scalar of the most probable action: the expectation 0.5 P(S) + P(R) would put a
  // confident but not certain L (say 0.56 / 0.27 / 0.17) past the paper's 0.25 threshold into S.
  e.d = direction_scalar(static_cast<Direction>(sol.best));
  e.heading_rad = sol.fits[sol.best].pose[2];
  e.timings.stages_ms = {{"detect", t_detect}, {"fit", ms_since(t0) - t_detect}};
  return e;
}

void register_wake_fit(EstimatorRegistry& registry) {
  registry.add("wake_fit",
               "leader position and action from the pressure ports: a turbulent-jet model fitted in Ceres per "
               "direction hypothesis, after a still-water detection test",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 if (spec.rig == nullptr) throw ConfigError({spec.path + ": wake_fit needs the sensor rig"});
                 auto o = config::load<WakeFitOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<WakeFitEstimator>(spec.name, std::move(o), *spec.rig);
               },
               [] { return config::to_yaml(WakeFitOptions{}); });
}

}  // namespace trifuse::geometry
