// WakeModel: the mean flow the leader's two thrusters set up around the follower's head.
// Each running thruster is a turbulent round (propeller) jet from its propeller disc plus a sink
// on its intake side; the jets superpose by momentum flux (Reichardt's inductive theory), the
// river current adds to the flow and advects the jets. Simulator code only: no estimator may
// include this. Physics, numbers and sources: docs/simulator/pressure.md.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/problem.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

/// Parameters of the jet model (tags [S]/[D]/[E] in docs/simulator/pressure.md).
struct WakeOptions {
  /// Centreline decay constant B of u_c = B d0 U0 / x. 6 for a plain round jet [S]; a propeller
  /// jet with swirl spreads faster and decays faster, 2.8 (Blaauw & van de Kaa) [S].
  double centreline_decay_b = 2.8;
  /// Spreading rate S: velocity half-width b = S (x + x_v). 0.094 plain jet [S], 0.21 propeller
  /// jet [S]. Momentum conservation ties the two: B = sqrt(2 ln 2) / (2 S).
  double spread_rate_s = 0.21;
  /// Centreline turbulence intensity u'/u_c [E].
  double turbulence_intensity = 0.25;
  /// Correlation time of the turbulent fluctuation at a fixed point [E].
  double turbulence_time_s = 0.3;
  /// Speed of a starting jet's front as a fraction of the local centreline speed [E].
  double front_speed_ratio = 0.5;
  /// Time constant of the propeller's own spin-up after the command [E].
  double spin_up_s = 0.3;
  /// Intake sink on the suction side of each propeller (actuator-disc volume flux) on/off.
  bool intake_sink = true;
  /// Jets bend with the river current (advection of the jet axis) on/off.
  bool advect_with_current = true;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("centreline_decay_b", centreline_decay_b, "B in u_c = B d0 U0 / x beyond the core (6 plain jet, 2.8 propeller jet)");
    v("spread_rate_s", spread_rate_s, "half-velocity radius b = S (x + x_v) (0.094 plain jet, 0.21 propeller jet)");
    v("turbulence_intensity", turbulence_intensity, "centreline turbulence intensity u'/u_c");
    v("turbulence_time_s", turbulence_time_s, "correlation time of the turbulent fluctuation [s]");
    v("front_speed_ratio", front_speed_ratio, "speed of a starting jet's front / local centreline speed");
    v("spin_up_s", spin_up_s, "propeller spin-up time constant [s]");
    v("intake_sink", intake_sink, "model the suction (intake) side of each propeller as a sink");
    v("advect_with_current", advect_with_current, "river current advects and bends the jets");
  }
};

/// Mean flow and its turbulence level at a point.
struct FlowSample {
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< mean velocity, world frame
  double turbulence_rms_mps = 0.0;  ///< rms of the streamwise fluctuation (jets and current)
};

/// The thrusters' mean flow field. Cheap: a few dozen flops per thruster and point.
class WakeModel {
 public:
  WakeModel(const WakeOptions& options, const Water& water);

  /// Exit speed U0 = 2 sqrt(|T| / (2 rho A)) of a thruster of propeller diameter D [m/s].
  double exit_speed_mps(double thrust_n, double propeller_diameter_m) const;

  /// Mean velocity at `point_world`, with the jets fully established.
  Eigen::Vector3d velocity_world(const Eigen::Vector3d& point_world, const Scene& scene,
                                 const std::array<ThrusterState, 2>& thrusters) const;
  /// Mean velocity and turbulence level `time_running_s` after the thrusters started (the jet
  /// front takes time to travel; infinity means established).
  FlowSample flow(const Eigen::Vector3d& point_world, const Scene& scene, const std::array<ThrusterState, 2>& thrusters,
                  double time_running_s = std::numeric_limits<double>::infinity()) const;

  const WakeOptions& options() const { return options_; }

 private:
  WakeOptions options_;
  Water water_;
};

}  // namespace trifuse::sim
