// The renderer behind StereoCameraModel, private to the sim layer: its state (the per-case
// setup, the per-eye caches and work buffers) and its stages. Impl::render (camera_model.cpp)
// runs them in order for each frame:
//   1. per-frame draws; the caustic map at t                     camera_model.cpp
//   2. background cache: the pool ray-cast per head pose         camera_background.cpp
//   3. target cache: the target ray-cast per relative pose, or
//      the displacement that shifts the cached layer             camera_target.cpp
//   4. per eye: the background under this frame's caustics,      camera_background.cpp
//      then the target layer (spinning propellers), shifted      camera_target.cpp
//   5. particles: jets and marine snow, depth-tested splats      camera_particles.cpp
//   6. forward scatter, camera-motion blur                       camera_blur.cpp
//   7. sensor: exposure, vignetting, noise, gamma, 8-bit BGR;
//      the truth for tests                                       camera_sensor.cpp
// The lens and the per-pixel setup are in camera_lens.cpp, the light and the water path
// (Akkaynak-Treibitz) in camera_shading.cpp. docs/simulator/camera.md has the physics;
// CameraModel.ImagesArePinned pins the images.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "trifuse/sim/camera_model.hpp"
#include "trifuse/sim/caustic_map.hpp"
#include "trifuse/sim/pool_texture.hpp"

namespace trifuse::sim {

namespace camera_detail {
constexpr double kDeg = M_PI / 180.0;
constexpr double kWaterIndex = 1.333;
constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace camera_detail

struct StereoCameraModel::Impl {
  CameraSimOptions opt;
  Water water;
  StereoCamera rig;
  PinholeIntrinsics K;
  int W, H;
  std::uint64_t seed;
  PoolTexture texture;
  std::unique_ptr<CausticMap> caustics;  // built on first render (needs the pool size)
  Eigen::Vector3d light_dir;             // unit, toward the light, in water
  std::vector<float> ray_opt;            // 3 per pixel, unit direction in the optical frame
  std::vector<float> range_mult;         // per pixel multiplier on the range (non-uniform water)
  std::vector<float> vignette;           // per pixel

  struct Eye {
    Eigen::Isometry3d T_world_opt;
    // Background (pool only), valid for bg_head.
    bool bg_valid = false;
    Eigen::Matrix4d bg_head;
    std::vector<float> bg_t;        // first-hit range [m]
    std::vector<float> bg_direct;   // 3 per pixel: attenuated direct light (caustics modulate it)
    std::vector<float> bg_rest;     // 3 per pixel: attenuated ambient light + backscatter
    std::vector<float> bg_caustic;  // 3 per pixel: x, y, depth of the lit point; depth < 0: none
    std::vector<std::uint32_t> cz_pixel;     // pixels whose direct light the caustics modulate
    std::vector<CausticMap::Sample> cz_at;   // and where on the caustic map they are
    // Per-frame work buffers (reused).
    cv::Mat img, depth, noise, layer, lrange;
    std::vector<float> bg_zeff;     // effective range for forward scatter
    // Target layer in a region of interest.
    cv::Rect roi;
    std::vector<std::uint8_t> tg_hit;
    std::vector<float> tg_t, tg_col, tg_behind, tg_theta, tg_rho, tg_zeff;
    std::vector<std::int8_t> tg_prop;
  };
  std::array<Eye, 2> eyes;

  // Target cache reference.
  bool tg_valid = false;
  Eigen::Matrix3d tg_head_R;
  Eigen::Vector3d tg_head_t, tg_origin;
  double tg_heading = 0;
  TargetGeometry tg_geom;
  // For camera-motion blur.
  bool have_prev = false;
  double prev_t = 0;
  Eigen::Vector3d prev_head_t;

  /// The images of both eyes while a frame is composed: linear RGB (CV_32FC3), range along the
  /// ray (CV_32F, inf where nothing is hit) and the target's coverage (CV_8U).
  struct Frame {
    std::array<cv::Mat, 2> img, depth, mask;
  };
  /// The light of one background hit before the water path, its path length through the water
  /// and the point whose direct light the caustics modulate (when `caustic`).
  struct BackgroundLight {
    Eigen::Vector3d amb, dir;
    double z_total;
    Eigen::Vector3d lit_point;
    bool caustic;
  };
  struct Particle {
    Eigen::Vector3d p;
    double diameter;
    double albedo;
    double glint;  // extra brightness of an air bubble (total reflection at its rim)
  };

  /// Validates the options, scales the intrinsics, sets up the per-pixel rays and fields.
  Impl(const CameraSimOptions& o, const Water& w, const StereoCamera& r, std::uint64_t s);
  StereoImages render(const Scene& scene, const Eigen::Isometry3d& T_world_head, double t_s,
                      const std::array<ThrusterState, 2>& thrusters, Rng& rng, CameraTruth* truth);

  // Lens and per-pixel setup (camera_lens.cpp).
  void init_pixel_rays();
  void init_range_field();
  Eigen::Vector3d unproject(double u, double v) const;
  Eigen::Vector2d project(const Eigen::Vector3d& X) const;
  Eigen::Vector3d ray_world(const Eye& e, std::size_t i) const;
  double cam_depth(const PoolGeometry& pool) const;

  // Light and water path (camera_shading.cpp).
  void shade(const Eigen::Vector3d& albedo, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
             const Eigen::Vector3d& view_dir, double water_depth, double depth_cam, double specular, double shininess,
             Eigen::Vector3d& ambient, Eigen::Vector3d& direct) const;
  void water_path(double z_eff, Eigen::Vector3d& att, Eigen::Vector3d& backscatter) const;
  Eigen::Vector3d albedo_of(Material m) const;
  Eigen::Vector3d target_colour(const Scene& scene, const Hit& h, const Eigen::Vector3d& d, double z_eff) const;

  // Background (camera_background.cpp).
  void build_background(const Scene& scene, Eye& e);
  BackgroundLight background_light(const Scene& scene, const Hit& h, const Eigen::Vector3d& d, double dcam) const;
  void update_backgrounds(const Scene& scene, const Eigen::Isometry3d& T_world_head);
  void compose_background(int k, Frame& f);

  // Target (camera_target.cpp).
  cv::Rect target_roi(const Scene& scene, const Eye& e) const;
  void build_target(const Scene& scene, Eye& e);
  static void shrink_roi_to_hits(Eye& e);
  double blade_coverage(double theta, double rho, double phase, double sweep) const;
  Eigen::Vector3d update_target(const Scene& scene, const Eigen::Isometry3d& T_world_head, bool& recast);
  void build_target_layer(int k, const std::array<ThrusterState, 2>& thrusters, double t_s);
  void paste_target_layer(const Scene& scene, int k, const Eigen::Vector3d& delta, Frame& f);

  // Particles (camera_particles.cpp).
  void splat(cv::Mat& img, const cv::Mat& depth, const Eigen::Vector2d& uv, double r_px, double range,
             const Eigen::Vector3f& col) const;
  std::vector<Particle> draw_particles(const Scene& scene, const Eigen::Isometry3d& T_world_head,
                                       const std::array<ThrusterState, 2>& thrusters, Rng& rng) const;
  void render_particles(const Scene& scene, const std::vector<Particle>& particles, Frame& f) const;

  // Blur (camera_blur.cpp).
  void forward_scatter(Frame& f) const;
  void motion_blur(const Eigen::Isometry3d& T_world_head, double t_s, Frame& f);

  // Sensor and truth (camera_sensor.cpp).
  StereoImages sensor(std::uint64_t noise_seed, const Frame& f);
  void fill_truth(const Scene& scene, const Frame& f, const StereoImages& out, bool recast, CameraTruth& truth) const;
};

}  // namespace trifuse::sim
