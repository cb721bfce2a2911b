// Physics checks of the jet model: momentum theory exit speed, 1/x centreline decay, momentum
// flux conserved along the jet, reversed thrusters, intake sink, spin-up lag, current.
#include "trifuse/sim/wake_model.hpp"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace trifuse::sim {
namespace {

Scene straight_scene(double y = 2.0) {
  TargetPose pose;
  pose.x_m = 1.0;
  pose.y_m = y;
  return Scene(PoolGeometry{}, TargetGeometry{}, pose);
}

std::array<ThrusterState, 2> one(double thrust_n) {
  std::array<ThrusterState, 2> t{};
  t[0].thrust_n = thrust_n;
  return t;
}

TEST(WakeModel, ExitSpeedFromMomentumTheory) {
  const WakeModel m(WakeOptions{}, Water::pool());
  // U0 = 2 sqrt(T / (2 rho A)), A = pi D^2 / 4: 1 N, 45 mm, rho 998 -> 1.1205 m/s.
  EXPECT_NEAR(m.exit_speed_mps(1.0, 0.045), 2.0 * std::sqrt(1.0 / (2 * 998 * M_PI * 0.045 * 0.045 / 4)), 1e-12);
  EXPECT_NEAR(m.exit_speed_mps(4.0, 0.045) / m.exit_speed_mps(1.0, 0.045), 2.0, 1e-12);
}

TEST(WakeModel, CentrelineDecaysAsOneOverDistanceAndMomentumIsConserved) {
  for (const auto& [B, S] : {std::pair{6.0, 0.094}, std::pair{2.8, 0.21}}) {
    WakeOptions o;
    o.centreline_decay_b = B;
    o.spread_rate_s = S;
    o.intake_sink = false;
    const WakeModel m(o, Water::pool());
    const Scene scene = straight_scene();
    const Eigen::Vector3d c = scene.propeller_center(0);
    const Eigen::Vector3d e = -scene.pose().forward();
    const double thrust = 1.0;
    const auto u_at = [&](double x, double r) {
      return m.velocity_world(c + e * x + Eigen::Vector3d::UnitZ() * r, scene, one(thrust));
    };
    // Far field: u(2x) / u(x) = 1/2 (the finite source width matters only near the disc).
    const double u1 = u_at(0.6, 0).dot(e), u2 = u_at(1.2, 0).dot(e);
    const double a = 0.5 * 0.045 / std::sqrt(2.0);
    EXPECT_NEAR(u2 / u1, std::hypot(a, S * 0.6) / std::hypot(a, S * 1.2), 1e-9) << "B " << B;
    EXPECT_NEAR(u2 / u1, 0.5, 0.02) << "B " << B;
    EXPECT_NEAR(u_at(1.0, 0).dot(e), B * 0.045 / std::sqrt(2.0) * m.exit_speed_mps(thrust, 0.045) / 1.0,
                0.02 * u_at(1.0, 0).dot(e));
    EXPECT_GT(u1, 0);
    // Inside the core the centreline keeps the exit speed.
    EXPECT_NEAR(u_at(0.02, 0).norm(), m.exit_speed_mps(thrust, 0.045), 1e-9);
    // Momentum flux rho * integral u^2 dA over a cross-section: close to the thrust when B and S
    // are consistent (B = sqrt(2 ln 2) / (2 S)), at any distance in the far field.
    for (double x : {0.5, 1.0, 2.0}) {
      double flux = 0;
      const double dr = 0.0005;
      for (double r = 0.5 * dr; r < 5 * S * x + 0.05; r += dr) flux += 998.0 * std::pow(u_at(x, r).dot(e), 2) * 2 * M_PI * r * dr;
      const double consistent = std::sqrt(2 * std::log(2.0)) / (2 * S);
      const double expected = thrust * std::pow(B / consistent, 2);
      EXPECT_NEAR(flux / expected, 1.0, 0.01) << "B " << B << " x " << x;
    }
    // Half the centreline speed at r = b = sqrt((d0/2)^2 + (S x)^2).
    const double x = 1.0, b = std::hypot(0.5 * 0.045 / std::sqrt(2.0), S * x);
    EXPECT_NEAR(u_at(x, b).dot(e) / u_at(x, 0).dot(e), 0.5, 1e-9);
  }
}

TEST(WakeModel, ReversedThrusterBlowsAwayAndDrawsFromTheHead) {
  WakeOptions o;
  const WakeModel m(o, Water::pool());
  const Scene scene = straight_scene(1.0);
  const Eigen::Vector3d c = scene.propeller_center(0);
  const Eigen::Vector3d f = scene.pose().forward();
  // Forward thrust: the jet comes toward the head (-f), fast.
  EXPECT_LT(m.velocity_world(c - f * 0.3, scene, one(1.0)).dot(f), -0.1);
  // Reverse thrust: ahead of the leader (+f) the jet; on the head's side only the intake's
  // weak inflow, toward the propeller (+f).
  EXPECT_GT(m.velocity_world(c + f * 0.3, scene, one(-1.0)).dot(f), 0.1);
  const Eigen::Vector3d suck = m.velocity_world(c - f * 0.3, scene, one(-1.0));
  EXPECT_GT(suck.dot(f), 0.0);
  EXPECT_LT(suck.norm(), 0.01);
}

TEST(WakeModel, JetFrontArrivesAfterItsTravelTime) {
  const WakeModel m(WakeOptions{}, Water::pool());
  const Scene scene = straight_scene(1.0);
  const Eigen::Vector3d p = scene.propeller_center(0) - scene.pose().forward() * 0.4;
  const double full = m.flow(p, scene, one(1.0)).velocity_mps.norm();
  EXPECT_LT(m.flow(p, scene, one(1.0), 0.2).velocity_mps.norm(), 0.05 * full);
  EXPECT_NEAR(m.flow(p, scene, one(1.0), 30.0).velocity_mps.norm(), full, 1e-6 * full);
}

TEST(WakeModel, RiverCurrentAddsAndBendsTheJet) {
  Water river = Water::river();
  const WakeModel m(WakeOptions{}, river);
  TargetPose pose;
  pose.x_m = 1.0;
  pose.y_m = 2.0;
  pose.heading_rad = M_PI / 2;  // leader faces -x: its jets go along +x, across the current
  const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
  const std::array<ThrusterState, 2> off{};
  EXPECT_NEAR(m.velocity_world(Eigen::Vector3d(1, 1, 0.25), scene, off).y(), -river.current_mps, 1e-12);
  // Downstream of the jet's straight axis (smaller y) the jet is found, not on the axis itself.
  const Eigen::Vector3d c = scene.propeller_center(0);
  const Eigen::Vector3d on_axis = c + Eigen::Vector3d(0.8, 0, 0);
  double best_dy = 0, best = -1;
  for (double dy = -0.6; dy <= 0.0; dy += 0.01) {
    const double u = m.velocity_world(on_axis + Eigen::Vector3d(0, dy, 0), scene, one(1.0)).x();
    if (u > best) {
      best = u;
      best_dy = dy;
    }
  }
  EXPECT_LT(best_dy, -0.1);
}

TEST(WakeModel, ValidateReportsEveryBadField) {
  WakeOptions o;
  o.spread_rate_s = 0;
  o.centreline_decay_b = -1;
  o.turbulence_time_s = 0;
  o.front_speed_ratio = 2;
  const auto problems = o.validate();
  std::set<std::string> keys;
  for (const auto& p : problems) keys.insert(p.key);
  EXPECT_EQ(keys, (std::set<std::string>{"spread_rate_s", "centreline_decay_b", "turbulence_time_s", "front_speed_ratio"}));
  EXPECT_EQ(problems.size(), 4u);
  EXPECT_TRUE(WakeOptions{}.validate().empty());
}

}  // namespace
}  // namespace trifuse::sim
