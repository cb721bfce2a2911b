// SensorRig: where every sensor of the follower's sensing head sits and what it can see.
//
// Frames. World I: pool floor plane, x lateral [0, 2] m, y forward [0, 4] m, z up from the floor.
// Head H: origin at the centre of the head's front face, x right, y forward (the viewing
// direction), z up. T_world_head places H in I. Camera optical frames follow OpenCV (x right,
// y down, z along the optical axis); `T_head_camera_*` give the camera *body* frame in H (same
// axes as H: looking along +y), and optical() converts.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "trifuse/core/pose.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse {

/// Pinhole intrinsics with Brown-Conrady distortion (OpenCV order k1, k2, p1, p2, k3).
struct PinholeIntrinsics {
  int width_px = 320;
  int height_px = 240;
  double fx_px = 215.0;
  double fy_px = 215.0;
  double cx_px = 159.5;
  double cy_px = 119.5;
  Eigen::Matrix<double, 5, 1> distortion = Eigen::Matrix<double, 5, 1>::Zero();

  /// Intrinsics for a pinhole whose horizontal field of view is `hfov_rad`, centred.
  static PinholeIntrinsics from_fov(int width_px, int height_px, double hfov_rad);
  /// Same camera at another resolution (focal lengths and centre scale with the size).
  PinholeIntrinsics scaled_to(int width_px, int height_px) const;
  double horizontal_fov_rad() const;
  Eigen::Matrix3d K() const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("width_px", width_px, "image width");
    v("height_px", height_px, "image height");
    v("fx_px", fx_px, "focal length along u, in water (flat port included)");
    v("fy_px", fy_px, "focal length along v");
    v("cx_px", cx_px, "principal point u");
    v("cy_px", cy_px, "principal point v");
    v("distortion", distortion, "k1 k2 p1 p2 k3");
  }
};

/// The binocular camera: one intrinsics for both eyes (a factory-matched pair) and each eye's pose.
struct StereoCamera {
  PinholeIntrinsics intrinsics;
  Pose3 T_head_left;   ///< left camera body frame in H
  Pose3 T_head_right;  ///< right camera body frame in H
  double frame_rate_hz = 4.0;

  /// Distance between the two optical centres [m].
  double baseline_m() const;
  /// Optical frame (OpenCV axes) of the left or right camera in H.
  Eigen::Isometry3d T_head_left_optical() const;
  Eigen::Isometry3d T_head_right_optical() const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("intrinsics", intrinsics);
    v("T_head_left", T_head_left, "left camera body frame (x right, y forward, z up) in the head frame");
    v("T_head_right", T_head_right, "right camera body frame in the head frame");
    v("frame_rate_hz", frame_rate_hz, "frames per second");
  }
};

/// One ultrasonic ranger: a cone beam along its axis, first echo above threshold.
struct Ranger {
  std::string name = "a0";
  Eigen::Vector3d position_head_m = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;          ///< beam axis yaw from +y_head toward +x_head (clockwise from above)
  double pitch_deg = 0.0;        ///< beam axis elevation, positive up
  double half_angle_deg = 18.0;  ///< detection half-angle of the cone
  double min_range_m = 0.10;     ///< blind zone
  double max_range_m = 5.0;
  double rate_hz = 10.0;         ///< pings per second
  double slot_offset_s = 0.0;    ///< start of this ranger's time slot within a cycle

  /// Unit beam axis in the head frame.
  Eigen::Vector3d axis_head() const;
  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("name", name);
    v("position_head_m", position_head_m, "transducer face centre in H");
    v("yaw_deg", yaw_deg, "beam axis yaw, positive toward +x (right)");
    v("pitch_deg", pitch_deg, "beam axis elevation, positive up");
    v("half_angle_deg", half_angle_deg, "detection half-angle of the cone");
    v("min_range_m", min_range_m, "blind zone: no echo closer than this");
    v("max_range_m", max_range_m, "no echo beyond this");
    v("rate_hz", rate_hz, "pings per second");
    v("slot_offset_s", slot_offset_s, "start of this ranger's slot in the ping cycle");
  }
};

/// One pressure port: a sensor whose membrane faces `facing_head`.
struct PressurePort {
  std::string name = "p0";
  Eigen::Vector3d position_head_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d facing_head = Eigen::Vector3d::UnitY();  ///< outward normal of the port (unit)

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("name", name);
    v("position_head_m", position_head_m, "port centre in H");
    v("facing_head", facing_head, "outward unit normal of the port in H");
  }
};

/// Every sensor of the head and where the head is.
struct SensorRig {
  Pose3 T_world_head;  ///< head frame in the world (pool) frame
  StereoCamera camera;
  std::vector<Ranger> rangers;
  std::vector<PressurePort> pressure_ports;
  double pressure_rate_hz = 10.0;

  /// The paper's head: camera on top, four rangers in a fan (+-5, +-15 deg), a 3x3 port grid
  /// at 30 mm pitch; head at (1.0, 0.5, 0.25) m in the pool.
  static SensorRig paper_default();
  /// Loads from a YAML file (unknown keys, wrong types and invalid values throw ConfigError).
  static SensorRig load(const std::string& path);
  static SensorRig from_yaml(const YAML::Node& node, const std::string& source, const std::string& path = "");
  YAML::Node to_yaml() const;
  /// Writes to a YAML file atomically (temporary file, then rename).
  void save(const std::string& path) const;

  Eigen::Isometry3d T_world_head_iso() const { return T_world_head.isometry(); }

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("T_world_head", T_world_head, "head frame in the world frame");
    v("camera", camera);
    v("rangers", rangers);
    v("pressure_ports", pressure_ports);
    v("pressure_rate_hz", pressure_rate_hz, "pressure samples per second (all ports together)");
  }
};

}  // namespace trifuse
