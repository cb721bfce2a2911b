// Propulsion: what the leader's two thrusters do for each action (the paper's table
// "Propeller Configurations"), turned into signed thrust and rotation rate per thruster.
//
// A servo pulse of 1500 us is neutral; 2000 us full speed one way, 1000 us full the other.
// Thruster #1 (left, part 0) carries a propeller that pushes the leader forward when it turns
// CCW; #2 (right, part 1) a mirrored one that pushes forward when it turns CW. Hence straight
// (#1 2K CCW, #2 1K CW) pushes both forward; left (both CW) pushes #1 back and #2 forward, a
// yaw couple to the left; right (both CCW) the mirror image.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "trifuse/core/direction.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse::sim {

enum class Rotation { kCW, kCCW };

/// One thruster's command: servo pulse width and rotation direction.
struct ThrusterCommand {
  double pw_us = 1500.0;
  Rotation rotation = Rotation::kCW;
  template <class V>
  void fields(V& v) {
    v("pw_us", pw_us, "servo pulse width [us]; 1500 neutral, 1000/2000 full");
    v("rotation", rotation, "CW or CCW, seen from behind the leader");
  }
};

/// The two thrusters' commands for one action.
struct PropellerConfiguration {
  ThrusterCommand p1;  ///< #1, left
  ThrusterCommand p2;  ///< #2, right
  template <class V>
  void fields(V& v) {
    v("p1", p1, "propeller #1 (left)");
    v("p2", p2, "propeller #2 (right)");
  }
};

/// What one thruster does: signed thrust (+ pushes the leader forward, so its jet goes
/// backward, toward the follower) and the propeller's spin rate.
struct ThrusterState {
  double thrust_n = 0.0;
  double spin_hz = 0.0;  ///< signed: + is CCW seen from behind
};

struct Propulsion {
  double full_thrust_n = 0.7;         ///< forward thrust at full pulse [N] [E]: sized so the propeller jet is lost in the sensor noise beyond p_y = 0.9 m, as the paper observes (docs/simulator/pressure.md)
  double reverse_efficiency = 0.8;    ///< reverse thrust / forward thrust at the same pulse [E]
  double full_spin_hz = 60.0;         ///< propeller rotation at full pulse [E]
  PropellerConfiguration straight{{2000.0, Rotation::kCCW}, {1000.0, Rotation::kCW}};
  PropellerConfiguration left{{1000.0, Rotation::kCW}, {1000.0, Rotation::kCW}};
  PropellerConfiguration right{{2000.0, Rotation::kCCW}, {2000.0, Rotation::kCCW}};

  const PropellerConfiguration& configuration(Direction d) const;
  /// Thrust and spin of both thrusters for an action.
  std::array<ThrusterState, 2> thrusters(Direction d) const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("full_thrust_n", full_thrust_n, "forward thrust of one thruster at full pulse [N]");
    v("reverse_efficiency", reverse_efficiency, "reverse / forward thrust at equal pulse");
    v("full_spin_hz", full_spin_hz, "propeller revolutions per second at full pulse");
    v("straight", straight, "the paper's 'move straight' configuration");
    v("left", left, "the paper's 'turn left' configuration");
    v("right", right, "the paper's 'turn right' configuration");
  }
};

}  // namespace trifuse::sim

namespace trifuse::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<trifuse::sim::Rotation> {
  static std::vector<std::pair<trifuse::sim::Rotation, const char*>> items() {
    return {{trifuse::sim::Rotation::kCW, "CW"}, {trifuse::sim::Rotation::kCCW, "CCW"}};
  }
};
}  // namespace trifuse::config
