// wake_fit: localizes the leader and classifies its action from the relative-pressure window of
// the head's pressure ports, by fitting the estimator's own turbulent-jet model of the leader's
// two thrusters (Ceres, once per direction hypothesis L / S / R). A window whose wake does not
// stand above the still-water noise gives an invalid estimate, not a guess.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"

namespace trifuse::geometry {

/// The jet model's constants: starting values in the options, calibrated by fit().
struct WakeJetConstants {
  double spread_rate = 0.15;            ///< growth of the jet's half-velocity radius per metre
  double core_radius_m = 0.02;          ///< half-velocity radius at the propeller plane [m]
  double strength_m2_per_s = 0.02;      ///< centreline speed x radius at thrust scale 1 [m^2/s]
  double turbulence_intensity = 0.2;    ///< centreline u_rms / u_c
  double turbulence_width_ratio = 1.3;  ///< width of the turbulence profile over the mean's
  double turbulence_growth_m = 1.0;     ///< intensity grows as I (1 + s / this) along the jet [m]
  double side_coefficient = -0.2;       ///< port response to flow along its face (suction < 0)
  double jet_height_m = 0.0;            ///< jet axis height above the head frame origin [m]

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("spread_rate", spread_rate, "half-velocity radius growth per metre of jet");
    v("core_radius_m", core_radius_m, "half-velocity radius at the propeller plane [m]");
    v("strength_m2_per_s", strength_m2_per_s, "centreline speed times radius at thrust scale 1 [m^2/s]");
    v("turbulence_intensity", turbulence_intensity, "centreline turbulence u_rms / u_c");
    v("turbulence_width_ratio", turbulence_width_ratio, "turbulence profile width over the mean profile's");
    v("turbulence_growth_m", turbulence_growth_m, "the intensity grows as I (1 + s / this) along the jet [m]");
    v("side_coefficient", side_coefficient, "port response to flow along its face");
    v("jet_height_m", jet_height_m, "jet axis height above the head frame origin [m]");
  }
};

/// Still-water noise of the window features: starting values, measured by fit().
struct WakeNoise {
  double port_mean_sd_pa = 1.5;       ///< SD of one port's window mean (drift, baseline error)
  double ports_mean_sd_pa = 0.6;      ///< SD of the ports' average window mean
  double still_fluct_pa = 3.0;        ///< a port's fluctuation feature in still water
  double fluct_sd_pa = 0.35;          ///< SD of one port's fluctuation feature
  double ports_fluct2_pa2 = 9.0;      ///< the ports' average squared fluctuation in still water
  double ports_fluct2_sd_pa2 = 0.6;   ///< its SD
  double ports_var_pa2 = 11.0;        ///< the ports' average window variance in still water
  double ports_var_sd_pa2 = 1.1;      ///< its SD

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("port_mean_sd_pa", port_mean_sd_pa, "SD of one port's window mean in still water [Pa]");
    v("ports_mean_sd_pa", ports_mean_sd_pa, "SD of the ports' average window mean [Pa]");
    v("still_fluct_pa", still_fluct_pa, "fluctuation feature of a port in still water [Pa]");
    v("fluct_sd_pa", fluct_sd_pa, "SD of one port's fluctuation feature [Pa]");
    v("ports_fluct2_pa2", ports_fluct2_pa2, "ports' average squared fluctuation in still water [Pa^2]");
    v("ports_fluct2_sd_pa2", ports_fluct2_sd_pa2, "SD of that average [Pa^2]");
    v("ports_var_pa2", ports_var_pa2, "ports' average window variance (about each port's mean) in still water [Pa^2]");
    v("ports_var_sd_pa2", ports_var_sd_pa2, "SD of that average [Pa^2]");
  }
};

/// A Gaussian prior on the leader's (x, y) under one direction hypothesis: where leaders whose
/// wake reaches the ports were found in training (fit() sets it; the default is broad).
struct WakePositionPrior {
  std::array<double, 2> mean_m = {1.0, 1.2};
  std::array<double, 2> sd_m = {1.0, 1.0};
  double correlation = 0.0;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("mean_m", mean_m, "prior mean of the leader's world (x, y) [m]");
    v("sd_m", sd_m, "prior SD of x and y [m]");
    v("correlation", correlation, "correlation of x and y in the prior");
  }
};

/// One component of a hypothesis' location prior: where training leaders of one action stood
/// when their wake was detected. fit() makes one per training location; its weight is that
/// location's share of the action's detected windows.
struct WakeLocationPrior {
  int direction = 1;  ///< 0 L, 1 S, 2 R
  WakePositionPrior position;
  double weight = 1.0;
  /// What the ports read at this location beyond the jet model (per port, the median over the
  /// location's training windows with the model at the truth's pose): the component's model is
  /// the jet's prediction plus these. Empty: the jet alone.
  std::vector<double> mean_offset_pa;
  std::vector<double> fluct_offset_pa;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("direction", direction, "the action: 0 L, 1 S, 2 R");
    v("position", position, "Gaussian prior on the leader's world (x, y) [m]");
    v("weight", weight, "the component's weight within its action");
    v("mean_offset_pa", mean_offset_pa, "per port: window mean beyond the jet model at this location [Pa]");
    v("fluct_offset_pa", fluct_offset_pa, "per port: fluctuation beyond the jet model at this location [Pa]");
  }
};

/// Options of wake_fit. The constants and the noise are starting values that fit() replaces
/// with calibrated ones (unless `calibrate` is false).
struct WakeFitOptions {
  WakeJetConstants jet;
  WakeNoise noise;
  double thruster_spacing_m = 0.10;   ///< distance between the leader's two thrusters
  double water_density_kg_m3 = 998.0;
  double turn_heading_deg = 45.0;     ///< heading of L (+) and R (-) in the paper's cases
  double heading_prior_sd_deg = 10.0; ///< spread of the heading about each hypothesis' heading
  double thrust_prior_sd = 0.3;       ///< SD of the log thrust scale about 0
  WakePositionPrior prior_left, prior_straight, prior_right;  ///< position priors per hypothesis
  double position_prior_floor_m = 0.1;  ///< fit() never makes a prior SD narrower than this
  /// fit() gives each hypothesis a mixture prior over the training locations where its wake was
  /// detected (location_priors) instead of one Gaussian over all of them. Where test leaders
  /// stand where training leaders stood (the paper protocol), the jet's crossing of the array
  /// then tells L from R; elsewhere the components are where the leader may be, not a constraint.
  bool location_mixture = true;
  double location_prior_floor_m = 0.05;  ///< smallest SD of a location component [m]
  /// fit() records each location component's offsets beyond the jet model (what a leader
  /// returning to a trained location will load the ports with).
  bool location_offsets = true;
  std::vector<WakeLocationPrior> location_priors;  ///< calibrated by fit(); none: the single priors
  /// The mixture's weight on the hypothesis' single broad prior: a leader where no training
  /// leader stood (0: only the training locations).
  double novel_location_weight = 0.5;
  /// A mixture component whose coarse search ends this far above the best component's is not refined.
  double component_prune_cost = 20.0;
  std::array<double, 2> search_x_m = {0.2, 1.8};  ///< where the leader may be (world x)
  std::array<double, 2> search_y_m = {0.6, 2.2};  ///< and world y (beyond the head)
  int min_samples = 16;               ///< shortest usable window
  /// A port whose relative pressure exceeds this anywhere in the window is broken (saturated or
  /// failed), not feeling a wake: 0.5 rho u^2 is 4.5 kPa even for a 3 m/s jet.
  double max_plausible_pa = 5000.0;
  /// This many identical samples at the end of the window: the port is stuck (a live port's
  /// few-pascal noise never repeats that long).
  int stuck_run_samples = 10;
  double detection_false_alarm = 0.001;  ///< still-water probability of declaring a wake
  /// The false-alarm rate of the detection test that picks the training windows fit()
  /// calibrates on (the location components, priors, temperature, covariance scale, fit gate):
  /// confident wakes only, whatever detection_false_alarm an estimate is decided with. A looser
  /// detector then does not fill the calibration with windows near the noise.
  double calibration_false_alarm = 0.001;
  /// The detection test also scores the ports' window variance about their means: a far
  /// leader's wake still arriving raises it, where the consecutive differences of the
  /// fluctuation barely move. Off: the steady-jet model then misreads those far leaders' action
  /// (docs/estimators.md, wake_fit).
  bool detection_variance = false;
  /// A detected window whose best fit leaves squared normalized residuals (the jet model at the
  /// estimate's pose) above this factor times the 99th percentile of the training windows'
  /// (each fitted without its own location) is not a wake the model knows (a current, another
  /// disturbance): invalid. 0: no such test.
  double fit_gate_factor = 2.0;
  /// The calibrated bound on those residuals (fit() sets it; infinity: no bound).
  double fit_gate_residual = std::numeric_limits<double>::infinity();
  double model_error_fraction = 0.15; ///< model error SD per Pa of signal (calibrated)
  double temperature = 1.0;           ///< softmax temperature on the hypothesis costs (calibrated)
  double covariance_scale = 1.0;      ///< factor on the Ceres covariance (calibrated)
  int max_iterations = 40;            ///< Ceres iterations per hypothesis fit
  int starts_per_hypothesis = 1;      ///< distinct coarse-search starts refined by Ceres
  bool calibrate = true;              ///< fit() calibrates the constants on the training split
  int calibration_stride = 2;         ///< fit() uses every n-th training window of a case
  /// fit() calibrates the jet constants on leaders at most this far from the head: a far jet's
  /// front takes seconds to arrive and loads only part of the window, which the steady model
  /// would read as a faster spreading jet (and then spread every near pattern too wide).
  double jet_calibration_range_m = 0.8;

  const WakePositionPrior& prior(int direction) const {
    return direction == 0 ? prior_left : direction == 2 ? prior_right : prior_straight;
  }
  WakePositionPrior& prior(int direction) {
    return direction == 0 ? prior_left : direction == 2 ? prior_right : prior_straight;
  }

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("jet", jet, "jet model constants (starting values for fit)");
    v("noise", noise, "still-water noise of the features (starting values for fit)");
    v("thruster_spacing_m", thruster_spacing_m, "distance between the leader's thrusters [m]");
    v("water_density_kg_m3", water_density_kg_m3, "water density [kg/m^3]");
    v("turn_heading_deg", turn_heading_deg, "heading of a left (+) / right (-) turn [deg]");
    v("heading_prior_sd_deg", heading_prior_sd_deg, "heading prior SD about each hypothesis [deg]");
    v("thrust_prior_sd", thrust_prior_sd, "prior SD of the log thrust scale");
    v("prior_left", prior_left, "position prior under L (calibrated)");
    v("prior_straight", prior_straight, "position prior under S (calibrated)");
    v("prior_right", prior_right, "position prior under R (calibrated)");
    v("position_prior_floor_m", position_prior_floor_m, "smallest calibrated prior SD [m]");
    v("location_mixture", location_mixture, "fit() gives each hypothesis a mixture prior over its training locations");
    v("location_prior_floor_m", location_prior_floor_m, "smallest SD of a location component [m]");
    v("location_offsets", location_offsets, "fit() records each location component's pattern beyond the jet model");
    v("location_priors", location_priors, "the mixture components (calibrated); none: the single priors");
    v("novel_location_weight", novel_location_weight, "the mixture's weight on the single broad prior (a new location)");
    v("component_prune_cost", component_prune_cost,
      "a mixture component whose coarse search ends this far above the best one's is not refined; inf: refine all");
    v("search_x_m", search_x_m, "world x range the leader may occupy [m]");
    v("search_y_m", search_y_m, "world y range the leader may occupy [m]");
    v("min_samples", min_samples, "shortest usable pressure window [samples]");
    v("max_plausible_pa", max_plausible_pa, "a port beyond this |relative pressure| is broken, the window unusable [Pa]");
    v("stuck_run_samples", stuck_run_samples, "identical trailing samples that mark a port as stuck");
    v("detection_false_alarm", detection_false_alarm, "still-water probability of declaring a wake");
    v("calibration_false_alarm", calibration_false_alarm,
      "false-alarm rate of the detection that picks the training windows fit() calibrates on");
    v("detection_variance", detection_variance,
      "the detection test also scores the ports' window variance (slow turbulence of a weak wake)");
    v("fit_gate_factor", fit_gate_factor,
      "a window fitting worse than this times the training windows' 99th percentile is invalid; 0: off");
    v("fit_gate_residual", fit_gate_residual, "calibrated bound on a fit's squared normalized residuals (inf: none)");
    v("model_error_fraction", model_error_fraction, "model error SD per Pa of signal");
    v("temperature", temperature, "softmax temperature on the hypothesis costs");
    v("covariance_scale", covariance_scale, "factor on the Ceres covariance");
    v("max_iterations", max_iterations, "Ceres iterations per hypothesis fit");
    v("starts_per_hypothesis", starts_per_hypothesis, "coarse-search starts refined by Ceres per hypothesis");
    v("calibrate", calibrate, "calibrate the model on the training split in fit()");
    v("calibration_stride", calibration_stride, "fit() uses every n-th training window of a case");
    v("jet_calibration_range_m", jet_calibration_range_m, "fit() calibrates the jet constants on leaders this near [m]");
  }
};

/// What one hypothesis fit found (exposed for tests and diagnostics).
struct WakeHypothesisFit {
  bool ok = false;
  double cost = 0.0;                 ///< 0.5 sum of squared residuals, priors included
  std::array<double, 4> pose{};      ///< x [m], y [m], heading [rad], log thrust scale
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();  ///< unscaled Ceres covariance of x, y
};

/// The estimator. Not thread-safe; clone() gives an independent copy with the fitted state.
class WakeFitEstimator : public Estimator {
 public:
  WakeFitEstimator(std::string name, WakeFitOptions options, const SensorRig& rig);

  std::string name() const override { return name_; }
  Modalities required() const override { return Modality::kPressure; }
  Modalities fit_modalities() const override { return Modality::kPressure; }
  std::unique_ptr<Estimator> clone() const override;
  /// Calibrates the noise, the jet constants, the model error, the temperature and the
  /// covariance scale on the training split (pressure only).
  void fit(const LabelledSource& train) override;

  /// The options with every calibrated value in place.
  const WakeFitOptions& calibrated() const { return options_; }
  /// calibrated(), with calibrate: false.
  YAML::Node fitted_config(const std::string& dir) const override;
  /// The detection statistic of a window and its threshold (NaN when the window is unusable).
  double detection_statistic(const PressureWindow& window) const;
  double detection_threshold() const;
  /// Fits one hypothesis (0 L, 1 S, 2 R) to a usable window (for tests and diagnostics).
  WakeHypothesisFit fit_hypothesis(const PressureWindow& window, int direction) const;

 protected:
  Estimate estimate_impl(const Observation& obs) override;

 private:
  struct Geometry;
  std::string name_;
  WakeFitOptions options_;
  std::shared_ptr<const Geometry> geometry_;
};

/// Registers the type `wake_fit`.
void register_wake_fit(EstimatorRegistry& registry);

}  // namespace trifuse::geometry
