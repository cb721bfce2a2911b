#include "trifuse/sim/wake_model.hpp"

#include <algorithm>
#include <cmath>

namespace trifuse::sim {

namespace {
constexpr double kLn2 = 0.69314718055994530942;
}  // namespace

std::vector<Problem> WakeOptions::validate() const {
  Problems p;
  p.require(centreline_decay_b > 0 && centreline_decay_b < 20, "centreline_decay_b",
            "must be in (0, 20) (got " + format_number(centreline_decay_b) + ")");
  p.require(spread_rate_s > 0 && spread_rate_s < 1, "spread_rate_s", "must be in (0, 1) (got " + format_number(spread_rate_s) + ")");
  p.require(turbulence_intensity >= 0 && turbulence_intensity < 1, "turbulence_intensity",
            "must be in [0, 1) (got " + format_number(turbulence_intensity) + ")");
  p.require(turbulence_time_s > 0, "turbulence_time_s", "must be > 0 (got " + format_number(turbulence_time_s) + ")");
  p.require(front_speed_ratio > 0 && front_speed_ratio <= 1, "front_speed_ratio",
            "must be in (0, 1] (got " + format_number(front_speed_ratio) + ")");
  p.require(spin_up_s >= 0, "spin_up_s", "must be >= 0 (got " + format_number(spin_up_s) + ")");
  return p.take();
}

WakeModel::WakeModel(const WakeOptions& options, const Water& water) : options_(options), water_(water) {}

double WakeModel::exit_speed_mps(double thrust_n, double propeller_diameter_m) const {
  const double area = M_PI * 0.25 * propeller_diameter_m * propeller_diameter_m;
  return 2.0 * std::sqrt(std::abs(thrust_n) / (2.0 * water_.density_kg_m3 * area));
}

Eigen::Vector3d WakeModel::velocity_world(const Eigen::Vector3d& point_world, const Scene& scene,
                                          const std::array<ThrusterState, 2>& thrusters) const {
  return flow(point_world, scene, thrusters).velocity_mps;
}

FlowSample WakeModel::flow(const Eigen::Vector3d& p, const Scene& scene, const std::array<ThrusterState, 2>& thrusters,
                           double time_running_s) const {
  const WakeOptions& o = options_;
  const Eigen::Vector3d current(0.0, -water_.current_mps, 0.0);
  const double D = scene.target().propeller_diameter_m;
  const double area = M_PI * 0.25 * D * D;
  const double d0 = D / std::sqrt(2.0);  // vena contracta of the slipstream
  const double B = o.centreline_decay_b;
  const double S = o.spread_rate_s;
  // Width b(x) = sqrt((d0/2)^2 + (S x)^2): the slipstream's radius at the disc, S x far away.
  // Centreline u_c = min(U0, B S d0 U0 / b): B d0 U0 / x far away, and the momentum flux
  // rho pi u_c^2 b^2 / (2 ln 2) is the same at every distance beyond the core.
  const auto width = [&](double s) { return std::hypot(0.5 * d0, S * s); };
  const double bc = B * S * d0;  // width at the end of the core
  const double x_core = bc > 0.5 * d0 ? std::sqrt(bc * bc - 0.25 * d0 * d0) / S : 0.0;
  const Eigen::Vector3d f = scene.pose().forward();
  const bool running_finite = std::isfinite(time_running_s);
  const double spin = running_finite && o.spin_up_s > 0 ? 1.0 - std::exp(-std::max(0.0, time_running_s) / o.spin_up_s)
                                                        : (running_finite && time_running_s < 0 ? 0.0 : 1.0);

  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  // sum of u |u| of the jets (Reichardt)
  Eigen::Vector3d induced = Eigen::Vector3d::Zero();   // intake sinks
  double turb_var = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double thrust = thrusters[static_cast<std::size_t>(i)].thrust_n;
    if (std::abs(thrust) < 1e-9) continue;
    const double U0 = exit_speed_mps(thrust, D) * std::sqrt(spin);  // thrust ramps with the spin-up
    if (U0 <= 0) continue;
    const Eigen::Vector3d e = thrust > 0 ? Eigen::Vector3d(-f) : f;  // jet direction
    const Eigen::Vector3d c = scene.propeller_center(i);
    // Mean transport time of jet fluid from the disc to axial distance s: integral of ds/u_c.
    const auto transport_time = [&](double s) {
      if (s <= 0) return 0.0;
      if (s <= x_core) return s / U0;
      // integral of b(s) / (U0 bc) ds with b = sqrt(a^2 + S^2 s^2)
      const double a = 0.5 * d0;
      const auto F = [&](double x) {
        const double w = width(x);
        return 0.5 * (x * w + a * a / S * std::asinh(S * x / a));
      };
      return x_core / U0 + (F(s) - F(x_core)) / (U0 * bc);
    };
    Eigen::Vector3d rel = p - c;
    double s = rel.dot(e);
    if (o.advect_with_current && water_.current_mps != 0.0 && s > 0) {
      // The jet fluid found at s left the disc transport_time(s) ago and drifted with the current.
      rel -= current * transport_time(s);
      s = rel.dot(e);
    }
    if (s > 0) {
      const double b = width(s);
      const double uc = s < x_core ? U0 : U0 * bc / b;
      const double r2 = std::max(0.0, rel.squaredNorm() - s * s);
      const double g = std::exp(-kLn2 * r2 / (b * b));
      double front = 1.0;
      if (running_finite) {
        // A starting jet's front advances at front_speed_ratio times the local centreline speed.
        const double t_arrive = transport_time(s) / o.front_speed_ratio;
        const double late = time_running_s - t_arrive;
        front = late <= 0 ? 0.0 : (o.spin_up_s > 0 ? 1.0 - std::exp(-late / std::max(o.spin_up_s, 1e-3)) : 1.0);
      }
      const double u = uc * g * front;
      momentum += e * (u * u);
      // Turbulence reaches further out than the mean profile (about sqrt(2) b).
      const double ut = o.turbulence_intensity * uc * std::sqrt(g) * front;
      turb_var += ut * ut;
    }
    if (o.intake_sink) {
      // Actuator-disc volume flux Q = A U0 / 2, drawn mostly from the upstream side (-e):
      // cardioid weight 1 - cos(angle to e), which keeps the total flux Q.
      const Eigen::Vector3d d = p - c;
      const double rr = std::max(d.norm(), 0.5 * D);
      const double q = area * 0.5 * U0;
      const double weight = 1.0 - d.dot(e) / rr;
      induced -= d / rr * (q * weight / (4.0 * M_PI * rr * rr));
    }
  }
  FlowSample out;
  const double mn = momentum.norm();
  const Eigen::Vector3d jets = mn > 0 ? Eigen::Vector3d(momentum / std::sqrt(mn)) : Eigen::Vector3d::Zero();
  out.velocity_mps = jets + induced + current;
  const double ct = water_.current_turbulence * water_.current_mps;
  out.turbulence_rms_mps = std::sqrt(turb_var + ct * ct);
  return out;
}

}  // namespace trifuse::sim
