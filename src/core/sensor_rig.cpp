#include "trifuse/core/sensor_rig.hpp"

#include <cmath>
#include <set>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/config.hpp"

namespace trifuse {

namespace {
constexpr double kDeg = M_PI / 180.0;

}  // namespace

PinholeIntrinsics PinholeIntrinsics::from_fov(int width_px, int height_px, double hfov_rad) {
  PinholeIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * width_px - 0.5;
  k.cy_px = 0.5 * height_px - 0.5;
  return k;
}

PinholeIntrinsics PinholeIntrinsics::scaled_to(int w, int h) const {
  PinholeIntrinsics k = *this;
  const double sx = static_cast<double>(w) / width_px;
  const double sy = static_cast<double>(h) / height_px;
  k.width_px = w;
  k.height_px = h;
  k.fx_px = fx_px * sx;
  k.fy_px = fy_px * sy;
  k.cx_px = (cx_px + 0.5) * sx - 0.5;
  k.cy_px = (cy_px + 0.5) * sy - 0.5;
  return k;
}

double PinholeIntrinsics::horizontal_fov_rad() const { return 2.0 * std::atan(0.5 * width_px / fx_px); }

Eigen::Matrix3d PinholeIntrinsics::K() const {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = fx_px;
  K(1, 1) = fy_px;
  K(0, 2) = cx_px;
  K(1, 2) = cy_px;
  return K;
}

std::vector<Problem> PinholeIntrinsics::validate() const {
  Problems p;
  p.require(width_px > 0, "width_px", "must be > 0 (got " + std::to_string(width_px) + ")");
  p.require(height_px > 0, "height_px", "must be > 0 (got " + std::to_string(height_px) + ")");
  p.require(fx_px > 0, "fx_px", "must be > 0 (got " + format_number(fx_px) + ")");
  p.require(fy_px > 0, "fy_px", "must be > 0 (got " + format_number(fy_px) + ")");
  p.require(cx_px >= 0 && cx_px <= width_px, "cx_px", "must lie inside the image [0, width_px]");
  p.require(cy_px >= 0 && cy_px <= height_px, "cy_px", "must lie inside the image [0, height_px]");
  return p.take();
}

namespace {
// Body frame (x right, y forward, z up) to OpenCV optical frame (x right, y down, z forward).
Eigen::Isometry3d body_to_optical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0,  //
      0, 0, 1,            //
      0, -1, 0;           // columns: optical x, y, z expressed in body axes
  return T;
}
}  // namespace

double StereoCamera::baseline_m() const {
  return (T_head_right.translation_m - T_head_left.translation_m).norm();
}
Eigen::Isometry3d StereoCamera::T_head_left_optical() const { return T_head_left.isometry() * body_to_optical(); }
Eigen::Isometry3d StereoCamera::T_head_right_optical() const { return T_head_right.isometry() * body_to_optical(); }

std::vector<Problem> StereoCamera::validate() const {
  Problems p;
  p.nested("intrinsics", intrinsics.validate());
  p.require(baseline_m() > 1e-4, "T_head_right", "the two cameras must not coincide (baseline 0)");
  p.require(frame_rate_hz > 0, "frame_rate_hz", "must be > 0 (got " + format_number(frame_rate_hz) + ")");
  return p.take();
}

Eigen::Vector3d Ranger::axis_head() const {
  const double yaw = yaw_deg * kDeg;
  const double pitch = pitch_deg * kDeg;
  return Eigen::Vector3d(std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch), std::sin(pitch));
}

std::vector<Problem> Ranger::validate() const {
  Problems p;
  p.require(!name.empty(), "name", "must not be empty");
  p.require(half_angle_deg > 0 && half_angle_deg < 90, "half_angle_deg", "must be in (0, 90) (got " + format_number(half_angle_deg) + ")");
  p.require(min_range_m >= 0, "min_range_m", "must be >= 0 (got " + format_number(min_range_m) + ")");
  p.require(max_range_m > min_range_m, "max_range_m", "must be > min_range_m (got " + format_number(max_range_m) + ")");
  p.require(rate_hz > 0, "rate_hz", "must be > 0 (got " + format_number(rate_hz) + ")");
  p.require(slot_offset_s >= 0 && (rate_hz <= 0 || slot_offset_s < 1.0 / rate_hz), "slot_offset_s",
            "must be in [0, 1/rate_hz)");
  return p.take();
}

std::vector<Problem> PressurePort::validate() const {
  Problems p;
  p.require(!name.empty(), "name", "must not be empty");
  p.require(std::abs(facing_head.norm() - 1.0) < 1e-3, "facing_head", "must be a unit vector (norm " + format_number(facing_head.norm()) + ")");
  return p.take();
}

std::vector<Problem> SensorRig::validate() const {
  Problems p;
  p.nested("camera", camera.validate());
  std::set<std::string> names;
  for (std::size_t i = 0; i < rangers.size(); ++i) {
    const std::string key = "rangers[" + std::to_string(i) + "]";
    p.nested(key, rangers[i].validate());
    p.require(names.insert(rangers[i].name).second, key + ".name", "duplicate sensor name '" + rangers[i].name + "'");
  }
  for (std::size_t i = 0; i < pressure_ports.size(); ++i) {
    const std::string key = "pressure_ports[" + std::to_string(i) + "]";
    p.nested(key, pressure_ports[i].validate());
    p.require(names.insert(pressure_ports[i].name).second, key + ".name",
              "duplicate sensor name '" + pressure_ports[i].name + "'");
  }
  p.require(pressure_rate_hz > 0, "pressure_rate_hz", "must be > 0 (got " + format_number(pressure_rate_hz) + ")");
  return p.take();
}

SensorRig SensorRig::paper_default() {
  SensorRig rig;
  rig.T_world_head.translation_m = Eigen::Vector3d(1.0, 0.5, 0.25);
  // 90 deg in air behind a flat port: tan(half angle) shrinks by the refractive index 1.333.
  const double hfov_water = 2.0 * std::atan(std::tan(45.0 * kDeg) / 1.333);
  rig.camera.intrinsics = PinholeIntrinsics::from_fov(320, 240, hfov_water);
  rig.camera.T_head_left.translation_m = Eigen::Vector3d(-0.03, 0.0, 0.07);
  rig.camera.T_head_right.translation_m = Eigen::Vector3d(0.03, 0.0, 0.07);
  rig.camera.frame_rate_hz = 4.0;
  const double offsets[4] = {-0.09, -0.03, 0.03, 0.09};
  const double yaws[4] = {-15.0, -5.0, 5.0, 15.0};
  for (int i = 0; i < 4; ++i) {
    Ranger r;
    r.name = "a" + std::to_string(i);
    r.position_head_m = Eigen::Vector3d(offsets[i], 0.0, -0.07);
    r.yaw_deg = yaws[i];
    r.half_angle_deg = 18.0;
    r.min_range_m = 0.10;
    r.max_range_m = 5.0;
    r.rate_hz = 10.0;
    r.slot_offset_s = 0.025 * i;
    rig.rangers.push_back(r);
  }
  // 3x3 grid at 30 mm pitch, row-major from the top-left as seen from behind the head.
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      PressurePort port;
      port.name = "p" + std::to_string(row * 3 + col);
      port.position_head_m = Eigen::Vector3d(0.03 * (col - 1), 0.0, 0.03 * (1 - row));
      port.facing_head = Eigen::Vector3d::UnitY();
      rig.pressure_ports.push_back(port);
    }
  rig.pressure_rate_hz = 10.0;
  return rig;
}

SensorRig SensorRig::from_yaml(const YAML::Node& node, const std::string& source, const std::string& path) {
  // Absent keys take the paper's rig, so a file can override just what differs.
  SensorRig rig = paper_default();
  config::load_into(rig, node, source, path);
  return rig;
}

SensorRig SensorRig::load(const std::string& path) { return from_yaml(config::load_file(path), path); }

YAML::Node SensorRig::to_yaml() const { return config::to_yaml(*this); }

void SensorRig::save(const std::string& path) const {
  write_file_atomically(path, "# trifuse sensor rig\n" + config::dump(to_yaml()) + "\n");
}

}  // namespace trifuse
