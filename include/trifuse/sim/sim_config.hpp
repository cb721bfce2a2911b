// SimConfig: everything `trifuse simulate` needs, one YAML file (configs/sim/*.yaml) with one
// top-level `seed`. Every physical parameter is a key; --set overrides any of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/camera_model.hpp"
#include "trifuse/sim/case_plan.hpp"
#include "trifuse/sim/fault.hpp"
#include "trifuse/sim/pressure_array_model.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/ranger_model.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/wake_model.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

/// The time line of one case (paper: 30 s of still water, then the propellers run).
struct Timeline {
  double still_water_s = 30.0;             ///< pressure only, propellers off (the baseline)
  double camera_start_after_run_s = 32.0;  ///< first frame once a 32 s pressure window has run
  int frames_per_case = 40;                ///< camera frames (at rig.camera.frame_rate_hz)
  double tail_s = 0.5;                     ///< rangers and pressure go on this long after the last frame

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("still_water_s", still_water_s, "still-water segment before the propellers start [s]");
    v("camera_start_after_run_s", camera_start_after_run_s, "first camera frame after the propellers start [s]");
    v("frames_per_case", frames_per_case, "camera frames per case");
    v("tail_s", tail_s, "rangers and pressure continue this long after the last frame [s]");
  }
};

/// A moving leader (variant `trajectory`): a unicycle that starts at the case's pose, moves
/// along its heading and turns as its action says, reflected off the grid's bounds.
struct TrajectoryOptions {
  double speed_mps = 0.01;
  double turn_rate_deg_s = 1.5;     ///< L turns left, R right, S holds its heading
  double wander_deg = 10.0;         ///< slow sinusoidal heading wander amplitude
  double wander_period_s = 40.0;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("speed_mps", speed_mps, "forward speed of the leader [m/s]");
    v("turn_rate_deg_s", turn_rate_deg_s, "yaw rate of turning leaders [deg/s]");
    v("wander_deg", wander_deg, "amplitude of a slow heading wander [deg]");
    v("wander_period_s", wander_period_s, "period of the heading wander [s]");
  }
};

/// The leader's frame shakes a few mm in the flow [E]: the one vibration model (LeaderMotion),
/// in the pose every sensor sees, so camera, rangers and wake agree.
struct VibrationOptions {
  double amplitude_m = 0.003;
  double frequency_hz = 1.7;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("amplitude_m", amplitude_m, "vibration amplitude of the target frame [m]");
    v("frequency_hz", frequency_hz, "dominant vibration frequency [Hz]");
  }
};

/// How images are stored.
struct OutputOptions {
  std::string image_format = "jpeg";  ///< jpeg | png
  int jpeg_quality = 90;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("image_format", image_format, "jpeg or png");
    v("jpeg_quality", jpeg_quality, "JPEG quality 1..100 the dataset writer applies (the one JPEG key)");
  }
};

struct SimConfig {
  std::uint64_t seed = 1;
  Variant variant = Variant::kPaper;
  int threads = 0;  ///< worker threads over cases; 0 = all cores
  SensorRig rig = SensorRig::paper_default();
  PoolGeometry pool;
  TargetGeometry target;
  Propulsion propulsion;
  Water water = Water::pool();
  Timeline timeline;
  CasePlanOptions cases;
  CameraSimOptions camera;
  AcousticSimOptions acoustic;
  WakeOptions wake;
  PressureSimOptions pressure;
  VibrationOptions vibration;
  TrajectoryOptions trajectory;
  std::vector<Fault> faults;
  OutputOptions output;

  /// Loads a config file, applies `overrides` (dotted.key=value), rejects unknown keys and
  /// invalid values (ConfigError lists them all). `water.preset` and `acoustic.preset`
  /// (pool | river) select the starting values of their section before its other keys apply.
  static SimConfig load(const std::string& path, const std::vector<std::string>& overrides = {});
  static SimConfig from_yaml(YAML::Node node, const std::string& source);
  YAML::Node to_yaml() const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("seed", seed, "seed of every random draw");
    v("variant", variant, "paper | field | offgrid | faults | trajectory");
    v("threads", threads, "worker threads over cases (0: all cores)");
    v("rig", rig, "the sensing head");
    v("pool", pool);
    v("target", target, "the leader's tail section");
    v("propulsion", propulsion, "thrust per action (paper table 'Propeller Configurations')");
    v("water", water, "optical, acoustic and flow properties of the water");
    v("timeline", timeline);
    v("cases", cases, "which cases to simulate");
    v("camera", camera, "stereo camera rendering and sensor model");
    v("acoustic", acoustic, "ultrasonic ranger model");
    v("wake", wake, "propeller jets");
    v("pressure", pressure, "pressure-port model");
    v("vibration", vibration);
    v("trajectory", trajectory, "moving leader (variant trajectory)");
    v("faults", faults, "injected sensor faults (variant faults)");
    v("output", output, "image storage");
  }
};

}  // namespace trifuse::sim
