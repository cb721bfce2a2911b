// StereoCameraModel: renders the follower's binocular camera looking into the pool (or river)
// at the leader's tail section. Ray casting against the Scene with a depth buffer, colour per
// channel from the revised Akkaynak-Treibitz underwater image-formation model, tiled floor and
// walls under animated surface caustics, Snell's window and total internal reflection at the
// surface, motion-blurred propeller discs, bubbles and particles in the jets, marine snow,
// forward scatter and non-uniform water (river), and a sensor model (shot + read noise,
// vignetting, exposure, gamma). The numbers and their sources are in docs/simulator/camera.md.
// Simulator code only: no estimator may include this.
//
// Cost: the static pool (per head pose) and the target (per relative head-target pose) are
// ray-cast once and cached; small relative displacements (the leader's vibration, the head's
// heave) shift the cached target layer with sub-pixel accuracy instead of re-casting.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "trifuse/core/observation.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

/// Every knob of the camera simulation. Tags in the docs: [S] sourced, [D] derived, [E] estimate.
struct CameraSimOptions {
  // Render size: the rig's intrinsics are scaled to it (PinholeIntrinsics::scaled_to).
  int width_px = 320;
  int height_px = 240;
  // Exposure and light.
  double exposure = 1.0;                 ///< linear gain applied to the whole image
  double exposure_time_s = 0.02;         ///< shutter time: propeller and camera-motion blur
  double illumination = 1.0;             ///< radiance of a white upward-facing Lambertian at camera depth
  double downwelling_k_factor = 1.0;     ///< K_d = factor * beta_D (irradiance decay with depth)
  double ambient_fraction = 0.35;        ///< share of diffuse (sky + scattered) light in the irradiance
  double light_zenith_deg = 25.0;        ///< direction of the direct light above the surface (in air)
  double light_azimuth_deg = 30.0;       ///< from +x toward +y
  double sky_radiance = 1.6;             ///< radiance seen through Snell's window (before Fresnel)
  // Pool tiles (floor and walls).
  double tile_size_m = 0.125;
  double grout_width_m = 0.004;
  Eigen::Vector3d tile_rgb = Eigen::Vector3d(0.74, 0.84, 0.88);
  Eigen::Vector3d grout_rgb = Eigen::Vector3d(0.30, 0.33, 0.35);
  double tile_variation = 0.06;          ///< per-tile brightness spread (uniform +- this)
  // Caustics: capillary-gravity ripples on the surface focus the direct light.
  double caustic_wavelength_m = 0.15;    ///< dominant ripple wavelength (pattern scale)
  double caustic_slope_rms = 0.03;       ///< RMS surface slope of the ripples
  int caustic_waves = 6;                 ///< number of superposed ripple trains
  double caustic_speed_factor = 1.0;     ///< multiplies the dispersion-relation frequency
  double caustic_texel_m = 0.025;        ///< resolution of the per-frame caustic map
  double caustic_max_gain = 4.0;         ///< clamp of the focusing gain at caustic lines
  // Target appearance.
  Eigen::Vector3d hull_rgb = Eigen::Vector3d(0.82, 0.82, 0.80);
  Eigen::Vector3d thruster_rgb = Eigen::Vector3d(0.05, 0.05, 0.055);
  Eigen::Vector3d propeller_rgb = Eigen::Vector3d(0.07, 0.07, 0.075);
  Eigen::Vector3d frame_rgb = Eigen::Vector3d(0.55, 0.56, 0.58);
  double frame_specular = 0.35;          ///< Blinn-Phong specular weight of the aluminium profile
  double frame_shininess = 24.0;
  int propeller_blades = 3;
  double blade_fraction = 0.45;          ///< share of the disc covered by blades (at rest)
  // Jets of running thrusters.
  int jet_particles_full_thrust = 80;    ///< bubbles + particles per jet and frame at full thrust
  double jet_reference_thrust_n = 0.7;   ///< "full thrust" for that count (Propulsion::full_thrust_n)
  double jet_particle_diameter_m = 0.0015;
  double jet_length_m = 0.6;             ///< how far entrained particles are drawn along the jet
  double jet_spread = 0.094;             ///< jet half-width growth (same S as the wake model)
  double bubble_fraction = 0.4;          ///< share of jet particles that are bright air bubbles
  // Marine snow (density from Water::particle_density_per_m3).
  double snow_diameter_m = 0.0008;
  double snow_max_range_m = 1.5;         ///< farther particles merge into the backscatter
  double snow_albedo = 0.7;
  // Small relative motion (the leader's vibration, TargetPose::offset_m; head heave).
  double shift_limit_m = 0.02;           ///< relative displacements above this re-cast the target
  // Sensor.
  double read_noise_sigma = 0.010;       ///< of full scale, linear
  double shot_noise_sigma_full_scale = 0.012;  ///< shot-noise sd at full scale (scales as sqrt(I))
  double vignetting = 0.25;              ///< relative fall-off at the image corner
  double gamma = 2.2;                    ///< output encoding I^(1/gamma)
  double forward_scatter_reference_width_px = 320;  ///< Water::forward_scatter_px_per_m is for this width

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("width_px", width_px, "render width (intrinsics scaled to it)");
    v("height_px", height_px, "render height");
    v("exposure", exposure, "linear gain on the image");
    v("exposure_time_s", exposure_time_s, "shutter time [s]: propeller and camera-motion blur");
    v("illumination", illumination, "radiance of an upward white Lambertian at camera depth");
    v("downwelling_k_factor", downwelling_k_factor, "K_d = factor * beta_D for the light's decay with depth");
    v("ambient_fraction", ambient_fraction, "share of diffuse light in the irradiance, 0..1");
    v("light_zenith_deg", light_zenith_deg, "zenith angle of the direct light in air [deg]");
    v("light_azimuth_deg", light_azimuth_deg, "azimuth of the direct light, from +x toward +y [deg]");
    v("sky_radiance", sky_radiance, "radiance through Snell's window");
    v("tile_size_m", tile_size_m, "pool tile pitch [m]");
    v("grout_width_m", grout_width_m, "grout line width [m]");
    v("tile_rgb", tile_rgb, "tile albedo (R, G, B)");
    v("grout_rgb", grout_rgb, "grout albedo (R, G, B)");
    v("tile_variation", tile_variation, "per-tile brightness spread (+-)");
    v("caustic_wavelength_m", caustic_wavelength_m, "dominant ripple wavelength [m]");
    v("caustic_slope_rms", caustic_slope_rms, "RMS slope of the surface ripples");
    v("caustic_waves", caustic_waves, "number of ripple trains");
    v("caustic_speed_factor", caustic_speed_factor, "multiplies the dispersion-relation frequency");
    v("caustic_texel_m", caustic_texel_m, "caustic map resolution [m]");
    v("caustic_max_gain", caustic_max_gain, "clamp of the focusing gain");
    v("hull_rgb", hull_rgb, "hull albedo");
    v("thruster_rgb", thruster_rgb, "thruster housing albedo");
    v("propeller_rgb", propeller_rgb, "propeller blade albedo");
    v("frame_rgb", frame_rgb, "aluminium frame albedo");
    v("frame_specular", frame_specular, "specular weight of the frame");
    v("frame_shininess", frame_shininess, "Blinn-Phong exponent of the frame");
    v("propeller_blades", propeller_blades, "blades per propeller");
    v("blade_fraction", blade_fraction, "share of the disc area covered by blades");
    v("jet_particles_full_thrust", jet_particles_full_thrust, "particles per jet and frame at full thrust");
    v("jet_reference_thrust_n", jet_reference_thrust_n, "thrust at which a jet carries jet_particles_full_thrust [N]");
    v("jet_particle_diameter_m", jet_particle_diameter_m, "mean jet particle / bubble diameter [m]");
    v("jet_length_m", jet_length_m, "length of the particle-laden part of the jet [m]");
    v("jet_spread", jet_spread, "jet half-width growth per metre");
    v("bubble_fraction", bubble_fraction, "share of jet particles that are air bubbles");
    v("snow_diameter_m", snow_diameter_m, "marine snow particle diameter [m]");
    v("snow_max_range_m", snow_max_range_m, "marine snow is drawn up to this range [m]");
    v("snow_albedo", snow_albedo, "marine snow albedo");
    v("shift_limit_m", shift_limit_m, "relative head-target displacement handled by an image shift [m]");
    v("read_noise_sigma", read_noise_sigma, "read noise sd, fraction of full scale");
    v("shot_noise_sigma_full_scale", shot_noise_sigma_full_scale, "shot noise sd at full scale");
    v("vignetting", vignetting, "relative fall-off at the corners, 0..1");
    v("gamma", gamma, "output gamma");
    v("forward_scatter_reference_width_px", forward_scatter_reference_width_px,
      "image width for which Water::forward_scatter_px_per_m is given");
  }
};

/// What was rendered, for tests and diagnostics (never for estimators).
struct CameraTruth {
  std::array<cv::Mat, 2> depth_m;      ///< per eye (0 left, 1 right), CV_32F range along the ray
  std::array<cv::Mat, 2> target_mask;  ///< per eye, CV_8U, 255 where the target covers the pixel
  std::array<double, 2> fraction_in_view{{0, 0}};  ///< share of target surface samples inside the image
  std::array<double, 2> contrast{{0, 0}};  ///< RMS luminance contrast target vs surrounding background
  std::array<double, 2> background_contrast{{0, 0}};  ///< same measure of the background ring itself
  bool target_recast = false;           ///< this frame ray-cast the target anew (cache miss)
};

/// RMS contrast of the target against the ring of background around it, on an 8-bit BGR image:
/// sqrt(mean over target pixels of (Y - Ybg)^2) / Ybg, Y luminance, Ybg mean of the ring
/// (mask dilated by ring_px minus mask dilated by 2 px). `background_rms` gets the ring's own
/// RMS contrast about its mean (texture + noise: the floor a visible target must exceed).
double target_contrast(const cv::Mat& bgr, const cv::Mat& mask, int ring_px, double* background_rms = nullptr);

/// Renders stereo pairs of one case. Construct once per case; call render() in time order.
class StereoCameraModel {
 public:
  StereoCameraModel(const CameraSimOptions& options, const Water& water, const StereoCamera& rig_camera,
                    std::uint64_t case_seed);
  ~StereoCameraModel();
  StereoCameraModel(const StereoCameraModel&) = delete;
  StereoCameraModel& operator=(const StereoCameraModel&) = delete;

  /// One stereo pair at time t_s, of the scene as posed (the leader's vibration is in
  /// scene.pose().offset_m) from the head at T_world_head: the camera adds no motion of its
  /// own. Per-frame randomness (particles, noise) comes from
  /// `rng`; the per-case static randomness (tile shades, ripples, water patchiness) from the seed.
  StereoImages render(const Scene& scene, const Eigen::Isometry3d& T_world_head, double t_s,
                      const std::array<ThrusterState, 2>& thrusters, Rng& rng, CameraTruth* truth = nullptr);

  /// The intrinsics used at the render size.
  const PinholeIntrinsics& intrinsics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes the documentation's sample images into `dir` (created if needed): the pool at
/// x = 1.0 and 0.6 for y = 0.9, 1.9, 2.9 (heading S) and river water at x = 1.0, y = 0.9 and 1.9,
/// left eye, PNG, at width x height. Returns the paths written.
std::vector<std::string> write_sample_images(const std::string& dir, int width_px = 320, int height_px = 240,
                                             std::uint64_t seed = 1);

}  // namespace trifuse::sim
