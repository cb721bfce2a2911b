// AcousticTrilateration (type `acoustic_trilateration`): the leader's position from the four
// rangers' latest echoes by robust nonlinear least squares (Ceres) over a model of the leader's
// tail. Echoes that match the pool's expected background are gated out, the beam cones decide
// which beams can have heard the leader, and the heading is one of a few hypotheses whose
// posterior weights the result (and, where the ranges carry evidence, the direction).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/geometry/environment_map.hpp"
#include "trifuse/geometry/leader_hull.hpp"

namespace trifuse::geometry {

/// Range noise of one echo: sigma(r) = floor + per_m * r, and a model-error term added in
/// quadrature (what the hull model leaves unexplained). fit() calibrates all three.
struct AcousticNoiseOptions {
  double sigma_floor_m = 0.0032;  ///< noise SD at zero range [m]
  double sigma_per_m = 0.00093;   ///< growth of the SD with range [m per m]
  double model_error_m = 0.003;   ///< SD of the hull model's error per echo [m]

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("sigma_floor_m", sigma_floor_m, "range noise SD at zero range [m]");
    v("sigma_per_m", sigma_per_m, "growth of the range noise SD per metre of range");
    v("model_error_m", model_error_m, "SD of the hull model's error, added in quadrature [m]");
  }
};

/// One calibrated local echo offset: what the echoes of one ranger off one kind of part (body or
/// post) read beyond the model for a leader at (x, y) with one of the heading hypotheses.
struct LocalEchoOffset {
  int ranger = 0;
  int heading_index = 0;  ///< index into heading_hypotheses_deg
  bool body = true;       ///< body (hull, thrusters) or frame post
  double x_m = 0.0;
  double y_m = 0.0;
  double offset_m = 0.0;  ///< median residual after the global corrections
  std::size_t count = 0;  ///< training echoes behind it

  template <class V>
  void fields(V& v) {
    v("ranger", ranger, "ranger index (rig order)");
    v("heading_index", heading_index, "index into heading_hypotheses_deg");
    v("body", body, "an echo off the body (true) or a frame post (false)");
    v("x_m", x_m, "where the leader stood [m]");
    v("y_m", y_m, "where the leader stood [m]");
    v("offset_m", offset_m, "median residual after the global corrections [m]");
    v("count", count, "training echoes behind it");
  }
};

/// The order of AcousticCalibration::local_offsets: by ranger, heading index, then body first.
inline bool local_offset_key_less(const LocalEchoOffset& a, const LocalEchoOffset& b) {
  if (a.ranger != b.ranger) return a.ranger < b.ranger;
  if (a.heading_index != b.heading_index) return a.heading_index < b.heading_index;
  return a.body && !b.body;
}

/// What fit() learned (or the defaults before it ran).
struct AcousticCalibration {
  std::vector<double> ranger_bias_m;      ///< per ranger (rig order): mean reading - model, body echoes
  double post_bias_m = 0.0;               ///< the same for post echoes
  std::vector<double> aspect_offset_m;    ///< per aspect bin: offset of the body echo beyond the model
  std::vector<LocalEchoOffset> local_offsets;  ///< kernel-smoothed over position; sorted by local_offset_key_less
  AcousticNoiseOptions noise;             ///< calibrated noise model
  /// Multiplies the solver's covariance, per band of the leader's range from the head
  /// (covariance_range_edges_m), where three or more beams hear the leader.
  std::vector<double> covariance_scale = {1.0};
  double covariance_scale_two_beams = 1.0;  ///< the same where only two beams hear the leader
  /// The temperature of the heading posterior per range band of the best seed (the bands of
  /// covariance_scale; the options' heading_temperature until fit() calibrates them).
  std::vector<double> heading_temperature = {2.0};
  std::vector<std::size_t> heading_decisions;  ///< per band: training frames its temperature was fitted on
  std::size_t echoes_used = 0;            ///< training echoes the calibration rests on

  /// Every problem of the values alone (finite, positive where they scale); the options check
  /// the sizes against the bands and hypotheses, the estimator against the rig.
  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("ranger_bias_m", ranger_bias_m, "per ranger: mean body-echo reading minus the model [m]");
    v("post_bias_m", post_bias_m, "the same for post echoes [m]");
    v("aspect_offset_m", aspect_offset_m, "per aspect bin over 0..90 deg: body-echo offset beyond the model [m]");
    v("local_offsets", local_offsets, "offsets by ranger, heading and where the leader stood");
    v("noise", noise, "calibrated range noise model");
    v("covariance_scale", covariance_scale, "covariance factor per range band (3 or more beams)");
    v("covariance_scale_two_beams", covariance_scale_two_beams, "covariance factor where two beams hear the leader");
    v("heading_temperature", heading_temperature, "heading posterior temperature per range band");
    v("heading_decisions", heading_decisions, "per band: training frames its temperature was fitted on");
    v("echoes_used", echoes_used, "training echoes the calibration rests on");
  }
};

/// Robust loss of the range residuals (in units of sigma).
enum class AcousticLoss { kCauchy, kHuber, kNone };

/// Which association alternatives a fit's heading also refines (association_alternatives).
enum class AssociationAlternatives {
  kNone,  ///< only the association the fit converged to
  kBody,  ///< an echo off one body part (hull, thrusters) that another body part also explains
  kAll    ///< any part, the frame posts included
};

/// Options of the `acoustic_trilateration` estimator.
struct AcousticTrilaterationOptions {
  LeaderHullOptions hull;
  double target_depth_offset_m = 0.0;  ///< leader's reference point above the head centre [m]
  std::vector<double> heading_hypotheses_deg = {45.0, 0.0, -45.0};  ///< candidate leader headings
  AcousticNoiseOptions noise;
  AcousticLoss loss = AcousticLoss::kCauchy;
  double loss_scale_sigma = 3.0;        ///< where the robust loss bends [sigma]
  double association_gate_m = 0.03;     ///< an echo farther than this (+ gate_sigma) from every part is not the leader's
  double association_gate_sigma = 4.0;  ///< ... plus this many sigma of its range
  /// Negative log-likelihood charged for an echo left unexplained (and for a silent beam whose
  /// cone holds the body): the log ratio of a perfect inlier's density, 1 / (sqrt(2 pi) sigma)
  /// with sigma about 3.4 mm (4.8), to an outlier's, p_out uniform over the 3.4 m before the
  /// background (p_out x 0.29 / m). A consensus reading (ping_consensus) is an outlier only
  /// when its pings have no majority, p_out 0.001-0.003 for the pool's 2 % outlier and 2 %
  /// dropout pings: 12-13. (10, the value before, is p_out 0.02: a single ping's rate.)
  double outlier_cost = 13.0;
  double cone_margin_deg = 1.5;         ///< tolerance of the cone tests (soft cone edge)
  /// A frame post inside a beam's cone (by more than the margin) must have been heard, as the
  /// hull and thrusters must: a beam that heard only the background rules out such poses too.
  bool silent_cone_excludes_posts = true;
  double max_age_s = 0.5;               ///< older readings are ignored
  bool ping_consensus = true;           ///< a reading most of a ranger's fresh pings agree on replaces its latest
  double ping_agreement_m = 0.05;       ///< pings within this of each other agree
  EnvironmentMapOptions environment_map;
  int background_rings = 6;             ///< rings of rays cast over each cone to predict the background
  double background_max_incidence_deg = 30.0;  ///< a surface within this of normal incidence is heard
  double background_gate_m = 0.05;      ///< an echo this close to the predicted background (or beyond) is background
  bool calibrate = true;                ///< fit() calibrates biases, noise, model error and covariance scale
  double calibration_gate_m = 0.03;     ///< training echoes this close to the truth's model are the leader's
  int aspect_bins = 9;                  ///< bins of the aspect-dependent echo offset over 0..90 deg
  bool calibrate_covariance = true;     ///< fit() scales the covariance so the training coverage is 95 %
  /// What the calibrated covariance scale multiplies. true (the default): the whole mixture
  /// covariance. false: the fits' own covariances only, the spread between the mixture's optima
  /// (headings, association alternatives), whose weights are calibrated already, added as it
  /// is. Measured on the quick profile (docs/estimators.md): false lifts unseen y 0.7's
  /// coverage95 from 0.850 to 0.883 but drops unseen two-beam coverage95 from 0.900 to 0.795.
  bool covariance_scale_spread = true;
  std::vector<double> covariance_range_edges_m = {1.0, 2.0};  ///< range bands of the covariance calibration
  double local_offset_bandwidth_m = 0.1;  ///< kernel width of the local echo offsets (0: none)
  double local_offset_prior_weight = 0.2; ///< kernel weight of "no local offset" (shrinks sparse estimates)
  bool direction_from_heading = true;   ///< direction probabilities from the heading posterior
  int max_iterations = 25;              ///< Ceres iterations per solve
  /// A solve ends when a step changes the cost (0.5 sum of squared normalized residuals) by less
  /// than this: a thousandth of a sigma^2, below what the heading posterior can tell apart at
  /// its smallest temperature (TinySolver's own default is 1e-6).
  double function_tolerance = 1e-3;
  /// The first Levenberg-Marquardt step's trust region (TinySolver's; its default 1e4 starts
  /// almost as Gauss-Newton). The cone constraints are zero until crossed, so the full step
  /// jumps into them and is rejected 4-5 times near the head; 1e2 starts with 1 % damping.
  double initial_trust_region_radius = 1e2;
  int starts = 2;                       ///< distinct starting positions refined per heading hypothesis
  double seed_step_deg = 1.0;           ///< bearing step of the starting-position sweep
  double seed_coarse_step_deg = 2.0;    ///< the sweep's first pass; seed_step_deg then refines its best bearings
  /// With hull.model_posts: also seed where two beams' echoes come off the same frame post. A
  /// post is vertical, so its echo range is horizontal: the two range circles (grown by the
  /// post's radius) meet at its axis, and each heading places the leader behind that point.
  /// Near the head a turned leader's posts ring two beams while its hull rings a third, and
  /// neither the reference-point intersections nor the sweep start near that pose.
  bool post_seeds = true;
  /// With hull.model_posts: also seed where one beam's echo comes off the body and another's off
  /// a frame post. At each heading the post's circle about its ranger, moved back by the post's
  /// offset from the reference point, meets the body's circle about the other ranger: a baseline
  /// of the post's offset (0.2 m), where two beams hearing the same post are 6 cm apart.
  bool mixed_post_seeds = true;
  /// A ranger reports its first echo: an echo is not matched to a part that lies more than the
  /// association gate behind an audible part inside the cone by more than cone_margin_deg and
  /// within the ranger's range limits (a part inside its blanking distance is not heard).
  bool first_echo_nearest = true;
  /// Each fit within heading_prune_cost temperatures of the best also refines its association
  /// alternatives: where another part explains an echo within the gate at the fit's pose, the
  /// pose with the echo off that part (association_alternatives()). The optima enter the
  /// posterior mixture together, weighted by their scores as the heading hypotheses are. Near the
  /// head one beam may hear the hull or a thruster, a few centimetres apart in range and
  /// centimetres apart in the pose they imply; the first association found is then confidently
  /// wrong. body: alternatives among the hull and thrusters (measured: as accurate as all, with
  /// 30 % fewer refinements); all: the frame posts too; none: the converged association only.
  AssociationAlternatives association_alternatives = AssociationAlternatives::kBody;
  /// With association_alternatives: an echo a fit leaves unexplained because the part that
  /// explains its range lies beside the beam's cone, by no more than this, also gives an
  /// alternative with the echo off that part (0: none) [deg].
  double alternative_cone_slack_deg = 4.5;
  /// A heading skips the bearing sweep when one of the range circles' pairwise intersections,
  /// after its radial step, explains every candidate echo, three or more, at a score below this
  /// (5: half an unexplained echo's cost). The sweep finds the bearing where the circles do not
  /// pin it; where they do, it costs half the estimator's time and finds no better pose. Two
  /// echoes always meet at their intersection, so two beams always sweep. 0: always sweep.
  double sweep_skip_score = 5.0;
  /// A heading's remaining starts are not refined once a refined start explains every
  /// candidate echo, three or more, at a score below this: the pose is pinned the way
  /// sweep_skip_score means, and a second start in the same valley costs as much as the first.
  /// 0: refine every start.
  double start_skip_score = 5.0;
  /// A heading whose best seed scores this many heading temperatures worse than the best seed
  /// of all is not refined (its posterior weight would be below e^-7.5).
  double heading_prune_cost = 7.5;
  /// Divides the heading hypotheses' score differences before their posterior weights. 1 takes
  /// the likelihood as modelled, echoes independent; the hull model's errors are shared by a
  /// pose's echoes, which leaves it overconfident. fit() replaces it, per range band
  /// (covariance_range_edges_m), with the temperature that maximizes the likelihood of the
  /// training leaders' headings (calibrate_heading_temperature); this value is used before
  /// fit(), without calibration, and in a band where fewer than 10 training frames decide.
  double heading_temperature = 2.0;
  bool calibrate_heading_temperature = true;  ///< fit() calibrates heading_temperature
  /// What fit() learned, as `trifuse fit` saves it (with calibrate: false); absent: the
  /// uncalibrated defaults above until fit() runs.
  std::optional<AcousticCalibration> calibration;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("hull", hull, "the leader's tail and the frame's posts, as measured");
    v("target_depth_offset_m", target_depth_offset_m, "leader's reference point above the head centre [m]");
    v("heading_hypotheses_deg", heading_hypotheses_deg, "candidate leader headings [deg, + toward -x]");
    v("noise", noise, "range noise model");
    v("loss", loss, "robust loss: cauchy, huber or none");
    v("loss_scale_sigma", loss_scale_sigma, "scale of the robust loss [sigma]");
    v("association_gate_m", association_gate_m, "max distance of an echo from the model to be the leader's [m]");
    v("association_gate_sigma", association_gate_sigma, "added to the gate: this many sigma of the range");
    v("outlier_cost", outlier_cost, "cost (negative log-likelihood) of declaring an echo an outlier");
    v("cone_margin_deg", cone_margin_deg, "tolerance of the beam-cone tests [deg]");
    v("silent_cone_excludes_posts", silent_cone_excludes_posts,
      "a beam that heard only the background rules out poses with a frame post inside its cone (with hull.model_posts)");
    v("max_age_s", max_age_s, "readings older than this are ignored [s]");
    v("ping_consensus", ping_consensus,
      "each ranger reads what most of its fresh pings (latest and previous) agree on, else its latest");
    v("ping_agreement_m", ping_agreement_m, "pings of one ranger within this of each other agree [m]");
    v("environment_map", environment_map, "the pool, for the predicted background echo");
    v("background_rings", background_rings, "rings of rays over each cone for the background prediction");
    v("background_max_incidence_deg", background_max_incidence_deg, "audible incidence of a surface [deg]");
    v("background_gate_m", background_gate_m, "an echo within this of the background (or beyond) is background [m]");
    v("calibrate", calibrate, "fit() calibrates biases, noise, model error, covariance scale");
    v("calibration_gate_m", calibration_gate_m, "training echoes within this of the truth's model are used [m]");
    v("aspect_bins", aspect_bins, "bins of the aspect-dependent echo offset over 0..90 deg");
    v("calibrate_covariance", calibrate_covariance, "fit() scales the covariance to 95 % training coverage");
    v("covariance_scale_spread", covariance_scale_spread,
      "the calibrated scale multiplies the mixture's spread too (true) or the fits' own covariances only (false)");
    v("covariance_range_edges_m", covariance_range_edges_m, "edges of the range bands calibrated apart [m]");
    v("local_offset_bandwidth_m", local_offset_bandwidth_m, "kernel width of the calibrated local echo offsets, 0: none [m]");
    v("local_offset_prior_weight", local_offset_prior_weight, "kernel weight of a zero local offset");
    v("direction_from_heading", direction_from_heading, "direction probabilities from the heading posterior");
    v("max_iterations", max_iterations, "Ceres iterations per solve");
    v("function_tolerance", function_tolerance,
      "a solve ends when a step changes the cost by less than this [sigma^2] (TinySolver's default: 1e-6)");
    v("initial_trust_region_radius", initial_trust_region_radius,
      "the first Levenberg-Marquardt step's trust region (TinySolver's default: 1e4)");
    v("starts", starts, "distinct starting positions refined per heading hypothesis");
    v("seed_step_deg", seed_step_deg, "bearing step of the starting-position sweep [deg]");
    v("seed_coarse_step_deg", seed_coarse_step_deg,
      "bearing step of the sweep's first pass, refined at seed_step_deg around its best bearings; <= seed_step_deg: one pass [deg]");
    v("post_seeds", post_seeds,
      "with hull.model_posts: also seed where two beams' echoes come off the same frame post");
    v("mixed_post_seeds", mixed_post_seeds,
      "with hull.model_posts: also seed where one beam's echo comes off the body and another's off a frame post");
    v("first_echo_nearest", first_echo_nearest,
      "an echo is not matched to a part behind an audible part surely inside the cone (the first echo)");
    v("association_alternatives", association_alternatives,
      "none, body or all: also refine the pose with an echo off another part that explains it within the gate, "
      "and mix the optima");
    v("alternative_cone_slack_deg", alternative_cone_slack_deg,
      "an unexplained echo whose part lies beside the cone by at most this gives an association alternative [deg]");
    v("sweep_skip_score", sweep_skip_score,
      "a heading skips the bearing sweep when a pairwise range-circle seed explains every candidate echo below this score; 0: always sweep");
    v("start_skip_score", start_skip_score,
      "a heading's other starts are not refined once a refined start explains every candidate echo (3 or more) below this score; 0: refine every start");
    v("heading_prune_cost", heading_prune_cost,
      "a heading whose best seed scores this many heading temperatures above the best seed of all is not refined; inf: refine all");
    v("heading_temperature", heading_temperature,
      "divides the heading hypotheses' score differences before their posterior weights (1: as modelled; fit() calibrates it)");
    v("calibrate_heading_temperature", calibrate_heading_temperature,
      "fit() sets heading_temperature to the one that maximizes the likelihood of the training headings");
    v("calibration", calibration, "what fit() learned (trifuse fit saves it); absent: uncalibrated until fit()");
  }
};

class AcousticTrilateration : public Estimator {
 public:
  /// Throws ConfigError when the options are invalid or the rig has no rangers.
  AcousticTrilateration(std::string name, const SensorRig& rig, AcousticTrilaterationOptions options);
  ~AcousticTrilateration() override;
  AcousticTrilateration(const AcousticTrilateration&);

  std::string name() const override { return name_; }
  Modalities required() const override { return Modality::kAcoustic; }
  void fit(const LabelledSource& train) override;
  std::unique_ptr<Estimator> clone() const override;
  /// The options with the calibration in place and calibrate: false.
  YAML::Node fitted_config(const std::string& dir) const override;

  const AcousticTrilaterationOptions& options() const { return options_; }
  const AcousticCalibration& calibration() const;

 protected:
  Estimate estimate_impl(const Observation& obs) override;

 private:
  struct State;
  struct SolveTrace;
  /// estimate_impl(), also reporting (when `trace` is set) how many echoes the chosen fit
  /// explains and each heading hypothesis' score.
  Estimate solve(const Observation& obs, SolveTrace* trace) const;
  /// fit()'s calibrations after the echoes': the heading temperature, then the covariance scales.
  void calibrate_heading_temperature(const LabelledSource& train, State& state) const;
  void calibrate_covariance(const LabelledSource& train, State& state) const;
  /// Index of the calibration range band of a leader `range_m` from the head.
  std::size_t range_band(double range_m) const;
  /// Horizontal range of a world position from the head (the first ranger's origin).
  double range_of(const Eigen::Vector2d& xy_m) const;
  std::string name_;
  AcousticTrilaterationOptions options_;
  std::shared_ptr<State> state_;  ///< rig beams, background, calibration (copied on fit)
};

/// Registers `acoustic_trilateration`.
void register_acoustic_trilateration(EstimatorRegistry& registry);

}  // namespace trifuse::geometry

namespace trifuse::config {
template <>
struct EnumNames<geometry::AcousticLoss> {
  static std::vector<std::pair<geometry::AcousticLoss, const char*>> items() {
    return {{geometry::AcousticLoss::kCauchy, "cauchy"}, {geometry::AcousticLoss::kHuber, "huber"},
            {geometry::AcousticLoss::kNone, "none"}};
  }
};
template <>
struct EnumNames<geometry::AssociationAlternatives> {
  static std::vector<std::pair<geometry::AssociationAlternatives, const char*>> items() {
    return {{geometry::AssociationAlternatives::kNone, "none"},
            {geometry::AssociationAlternatives::kBody, "body"},
            {geometry::AssociationAlternatives::kAll, "all"}};
  }
};
}  // namespace trifuse::config
