// RangerModel: what each 300 kHz ultrasonic ranger of the head reports when it pings. Rays are
// cast over the detection cone; each ray's echo is weighted by the two-way beam pattern, the
// surface's backscatter at its incidence angle, spreading and absorption; echoes are summed in
// range cells one pulse long and the first cell above the threshold is the echo ("first echo
// above threshold"). Surface- and floor-bounced paths to the target (mirror images), a blind
// zone, maximum range, the water's real speed of sound against the device's assumed one, noise
// growing with range, outliers, dropouts and ghost echoes of the previous slot complete it.
// Simulator code only: no estimator may include this. Numbers and sources:
// docs/simulator/acoustic.md.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

/// Shape of the transducer's one-way beam pattern inside the detection cone.
enum class BeamPattern { kGaussian, kPiston, kUniform };
/// What the device reports when it hears no echo (or drops the reading).
enum class DropoutReading { kNan, kMaxRange, kHold };

/// Parameters of the ranger model (tags [S]/[D]/[E] in docs/simulator/acoustic.md).
struct AcousticSimOptions {
  // Ray sampling of the cone (deterministic golden-angle spirals on spherical caps).
  int rays_background = 160;  ///< over the whole cone (pool surfaces)
  int rays_target = 240;      ///< concentrated on the body (hull, thrusters, propellers)
  int rays_frame = 64;        ///< on the rest of the target's bounding sphere (the frame)
  int rays_image = 24;        ///< on each mirror image (surface, floor) of the target
  // Beam and detection.
  BeamPattern beam_pattern = BeamPattern::kGaussian;
  double beam_width_3db_deg = 25.0;   ///< one-way full -3 dB width, 300 kHz, 10-16 mm face [D]
  double echo_threshold_db = -50.0;   ///< re the echo of a perfect plane reflector at 1 m on axis [E]
  double range_resolution_m = 0.03;   ///< range cell: half the pulse length c tau / 2 [E]
  double absorption_db_per_m = 0.02;  ///< fresh water at 300 kHz, one way [D]
  // Backscatter per surface: reflectivity R (energy), diffuse (Lambert) fraction mu, specular
  // lobe half-width: sigma(psi) = R (mu cos^2 psi + (1 - mu) exp(-(psi / lobe)^2)).
  double target_reflectivity = 0.8;
  double target_diffuse = 0.3;
  double target_lobe_deg = 20.0;
  double wall_reflectivity = 0.5;
  double floor_reflectivity = 0.5;
  double pool_diffuse = 0.002;        ///< Lambert mu = -27 dB [S, Mackenzie]
  double pool_lobe_deg = 5.0;
  double surface_reflectivity = 1.0;  ///< pressure-release air-water interface [S]
  double surface_diffuse = 0.0002;
  double surface_lobe_deg = 3.0;
  bool multipath = true;              ///< surface- and floor-bounced paths to the target
  // Device.
  double assumed_sound_speed_mps = 1482.0;  ///< the device converts time of flight with this [S]
  double noise_sigma_m = 0.003;             ///< sigma = noise_sigma_m + noise_sigma_per_m * range [E]
  double noise_sigma_per_m = 0.001;
  double outlier_probability = 0.02;        ///< reading uniform in [min, max] range [E]
  double dropout_probability = 0.02;        ///< no reading [E]
  double ghost_probability = 0.005;         ///< reads the previous slot's range instead [E]
  DropoutReading dropout_reading = DropoutReading::kNan;

  /// The river test's values: noisier, more outliers and dropouts.
  static AcousticSimOptions river();

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("rays_background", rays_background, "rays over the whole detection cone");
    v("rays_target", rays_target, "rays concentrated on the body (hull, thrusters, propellers)");
    v("rays_frame", rays_frame, "rays on the rest of the target's bounding sphere (frame)");
    v("rays_image", rays_image, "rays on each mirror image of the target (surface, floor)");
    v("beam_pattern", beam_pattern, "gaussian, piston or uniform one-way beam pattern inside the cone");
    v("beam_width_3db_deg", beam_width_3db_deg, "one-way full -3 dB beam width [deg]");
    v("echo_threshold_db", echo_threshold_db, "detection threshold re a perfect plane reflector at 1 m on axis [dB]");
    v("range_resolution_m", range_resolution_m, "range cell over which echoes add (c * pulse / 2) [m]");
    v("absorption_db_per_m", absorption_db_per_m, "acoustic absorption, one way [dB/m]");
    v("target_reflectivity", target_reflectivity, "energy reflectivity of the leader's parts");
    v("target_diffuse", target_diffuse, "diffuse (Lambert) share of the target's backscatter");
    v("target_lobe_deg", target_lobe_deg, "specular lobe half-width of the target [deg]");
    v("wall_reflectivity", wall_reflectivity, "energy reflectivity of the pool walls");
    v("floor_reflectivity", floor_reflectivity, "energy reflectivity of the pool floor");
    v("pool_diffuse", pool_diffuse, "Lambert coefficient of floor and walls");
    v("pool_lobe_deg", pool_lobe_deg, "specular lobe half-width of floor and walls [deg]");
    v("surface_reflectivity", surface_reflectivity, "energy reflectivity of the water surface (from below)");
    v("surface_diffuse", surface_diffuse, "diffuse share of the surface's backscatter");
    v("surface_lobe_deg", surface_lobe_deg, "specular lobe half-width of the surface [deg]");
    v("multipath", multipath, "surface- and floor-bounced echoes of the target");
    v("assumed_sound_speed_mps", assumed_sound_speed_mps, "speed of sound the device converts with [m/s]");
    v("noise_sigma_m", noise_sigma_m, "range noise sigma at zero range [m]");
    v("noise_sigma_per_m", noise_sigma_per_m, "growth of the range noise sigma per metre of range");
    v("outlier_probability", outlier_probability, "probability of a reading uniform in [min, max] range");
    v("dropout_probability", dropout_probability, "probability of a dropped reading");
    v("ghost_probability", ghost_probability, "probability of reading the previous slot's echo");
    v("dropout_reading", dropout_reading, "what a dropout or a missing echo reads: nan, max_range or hold");
  }
};

/// What produced a ping's reading (for tests and diagnostics).
enum class EchoSource { kNone, kTarget, kWall, kEndWall, kFloor, kSurface, kSurfaceBounce, kFloorBounce, kGhost, kOutlier, kDropout };
const char* to_string(EchoSource s);

struct PingTruth {
  EchoSource source = EchoSource::kNone;  ///< what the reading came from
  EchoSource echo = EchoSource::kNone;    ///< the physical echo detected (before outlier/dropout/ghost)
  Material material = Material::kNone;    ///< material of the echoing surface
  int part = -1;                          ///< thruster/propeller index of a target part
  double true_range_m = std::numeric_limits<double>::quiet_NaN();  ///< geometric (path) range of the echo
  double echo_level_db = -std::numeric_limits<double>::infinity();  ///< level of the detected cell
  double body_fraction = 0.0;  ///< share of the detected echo's energy from the hull, thrusters, propellers
};

/// One case's rangers. Carries the state the device has from ping to ping (last readings for
/// `hold` and ghost echoes), so ping in time order.
class RangerModel {
 public:
  RangerModel(const AcousticSimOptions& options, const Water& water, const std::vector<Ranger>& rangers);

  /// The range ranger `ranger` reports for a ping at t_s [m]; NaN when nothing is heard and
  /// dropout_reading is nan.
  double ping(const Scene& scene, const Eigen::Isometry3d& T_world_head, int ranger, double t_s, Rng& rng,
              PingTruth* truth = nullptr);

  /// The physical echo alone (no noise, no device effects): path range [m] and what made it.
  PingTruth echo(const Scene& scene, const Eigen::Isometry3d& T_world_head, int ranger) const;

  /// One-way beam pattern (intensity) at angle theta from the axis.
  double beam(double theta_rad) const;

  const AcousticSimOptions& options() const { return options_; }

 private:
  double backscatter(Material m, double cos_psi) const;

  AcousticSimOptions options_;
  Water water_;
  std::vector<Ranger> rangers_;
  std::vector<double> last_valid_m_;
  double last_ping_m_ = std::numeric_limits<double>::quiet_NaN();
  double last_ping_t_s_ = -1e300;
  std::vector<double> beam_norms_;  // integral of the two-way pattern over each ranger's cone
  double piston_ka_ = 1.0;
};

}  // namespace trifuse::sim

namespace trifuse::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<trifuse::sim::BeamPattern> {
  static std::vector<std::pair<trifuse::sim::BeamPattern, const char*>> items() {
    return {{trifuse::sim::BeamPattern::kGaussian, "gaussian"},
            {trifuse::sim::BeamPattern::kPiston, "piston"},
            {trifuse::sim::BeamPattern::kUniform, "uniform"}};
  }
};
template <>
struct EnumNames<trifuse::sim::DropoutReading> {
  static std::vector<std::pair<trifuse::sim::DropoutReading, const char*>> items() {
    return {{trifuse::sim::DropoutReading::kNan, "nan"},
            {trifuse::sim::DropoutReading::kMaxRange, "max_range"},
            {trifuse::sim::DropoutReading::kHold, "hold"}};
  }
};
}  // namespace trifuse::config
