// PressureArrayModel: what the head's MS5837 pressure ports read, sample by sample: the
// atmosphere and the water column above each port (at the head pose it is given: head heave
// comes from HeadMotion, as for every sensor), the dynamic pressure of the thrusters' wake and
// the river current at the port with the port's angular response,
// the wake's turbulent fluctuation (Gauss-Markov in time, partly shared between ports), and the
// sensor's own offset, drift, noise and 1 Pa output step. Simulator code only: no estimator may
// include this. Physics, numbers and sources: docs/simulator/pressure.md.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/wake_model.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

/// Parameters of the port and sensor model (tags in docs/simulator/pressure.md).
struct PressureSimOptions {
  double atmospheric_pa = 101325.0;       ///< air pressure on the water surface [S, standard]
  double gravity_mps2 = 9.81;             ///< rho g = 9.79 Pa/mm with rho = 998 [D]
  // Port response: a port reads C(theta) 0.5 rho |u|^2, theta between the flow coming in and
  // the port's inward normal. C = cos^2 + c_side sin^2 in front, c_side sin^2 + c_back cos^2 behind.
  double port_side_coefficient = -0.3;    ///< flow along the face: slight suction [E]
  double port_back_coefficient = -0.4;    ///< flow from behind: base pressure of a bluff body [E]
  double turbulence_port_correlation = 0.5;  ///< share of the fluctuation common to all ports [E]
  // Sensor (MS5837-02BA).
  double offset_sd_pa = 400.0;            ///< per-sensor offset, removed by the still-water baseline [S, E]
  double drift_sd_pa = 2.0;               ///< Gauss-Markov drift [E]
  double drift_tau_s = 5.0;
  double white_noise_pa = 2.8;            ///< RMS at OSR 2048 [S]
  double quantization_pa = 1.0;           ///< output step [S]

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("atmospheric_pa", atmospheric_pa, "air pressure on the water surface [Pa]");
    v("gravity_mps2", gravity_mps2, "gravitational acceleration [m/s^2]");
    v("port_side_coefficient", port_side_coefficient, "pressure coefficient for flow along the port's face");
    v("port_back_coefficient", port_back_coefficient, "pressure coefficient for flow from behind the port");
    v("turbulence_port_correlation", turbulence_port_correlation, "share (0..1) of the turbulent fluctuation common to all ports");
    v("offset_sd_pa", offset_sd_pa, "sd of each sensor's constant offset [Pa]");
    v("drift_sd_pa", drift_sd_pa, "stationary sd of each sensor's Gauss-Markov drift [Pa]");
    v("drift_tau_s", drift_tau_s, "correlation time of the drift [s]");
    v("white_noise_pa", white_noise_pa, "RMS white noise per sample [Pa]");
    v("quantization_pa", quantization_pa, "output step [Pa]");
  }
};

/// One case's pressure array: per-sensor offsets drawn at construction, state (drift,
/// turbulence, propeller start time) carried from sample to sample.
class PressureArrayModel {
 public:
  PressureArrayModel(const PressureSimOptions& options, const WakeOptions& wake, const Water& water, const SensorRig& rig,
                     Rng& rng);

  /// Time between samples: the rig's pressure_rate_hz, the one source of the sampling rate
  /// (the drift and turbulence processes step with it).
  double sample_period_s() const { return sample_period_s_; }

  /// Absolute pressure [Pa] of every port in rig order, quantized, with the head at
  /// `T_world_head` (HeadMotion's pose: the model adds no head motion of its own). Call every
  /// sample_period_s(), in time order; the propellers count as started at the first call with
  /// non-zero thrust.
  Eigen::VectorXd sample(const Scene& scene, const Eigen::Isometry3d& T_world_head,
                         const std::array<ThrusterState, 2>& thrusters, double t_s, Rng& rng);

  /// The port response C(theta) for a flow of direction `flow_dir` (unit) on a port of outward
  /// normal `normal` (unit).
  double port_coefficient(const Eigen::Vector3d& flow_dir, const Eigen::Vector3d& normal) const;

  const Eigen::VectorXd& offsets_pa() const { return offsets_pa_; }
  const WakeModel& wake() const { return wake_; }

 private:
  PressureSimOptions options_;
  double sample_period_s_;
  WakeModel wake_;
  Water water_;
  std::vector<PressurePort> ports_;
  Eigen::VectorXd offsets_pa_;
  std::vector<GaussMarkov> drift_;
  std::vector<GaussMarkov> turbulence_;  // one per port, then the common one
  bool running_ = false;
  double start_s_ = 0.0;
};

}  // namespace trifuse::sim
