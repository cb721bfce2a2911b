#include "trifuse/sim/propulsion.hpp"

#include <algorithm>
#include <cmath>

namespace trifuse::sim {

const PropellerConfiguration& Propulsion::configuration(Direction d) const {
  switch (d) {
    case Direction::kLeft: return left;
    case Direction::kRight: return right;
    case Direction::kStraight: break;
  }
  return straight;
}

std::array<ThrusterState, 2> Propulsion::thrusters(Direction d) const {
  const PropellerConfiguration& c = configuration(d);
  std::array<ThrusterState, 2> out{};
  const ThrusterCommand* cmds[2] = {&c.p1, &c.p2};
  // #1 pushes forward turning CCW, #2 (mirrored blades) turning CW.
  const Rotation forward_rotation[2] = {Rotation::kCCW, Rotation::kCW};
  for (int i = 0; i < 2; ++i) {
    const double level = std::clamp(std::abs(cmds[i]->pw_us - 1500.0) / 500.0, 0.0, 1.0);
    const bool forward = cmds[i]->rotation == forward_rotation[i];
    out[i].thrust_n = level * full_thrust_n * (forward ? 1.0 : -reverse_efficiency);
    out[i].spin_hz = level * full_spin_hz * (cmds[i]->rotation == Rotation::kCCW ? 1.0 : -1.0);
  }
  return out;
}

std::vector<Problem> Propulsion::validate() const {
  Problems p;
  p.require(full_thrust_n > 0, "full_thrust_n", "must be > 0");
  p.require(reverse_efficiency > 0 && reverse_efficiency <= 1.5, "reverse_efficiency", "must be in (0, 1.5]");
  p.require(full_spin_hz >= 0, "full_spin_hz", "must be >= 0");
  for (const auto* name : {"straight", "left", "right"}) {
    const auto& c = std::string(name) == "straight" ? straight : std::string(name) == "left" ? left : right;
    p.require(c.p1.pw_us >= 900 && c.p1.pw_us <= 2100, std::string(name) + ".p1.pw_us", "must be in [900, 2100]");
    p.require(c.p2.pw_us >= 900 && c.p2.pw_us <= 2100, std::string(name) + ".p2.pw_us", "must be in [900, 2100]");
  }
  return p.take();
}

}  // namespace trifuse::sim
