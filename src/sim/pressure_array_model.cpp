#include "trifuse/sim/pressure_array_model.hpp"

#include <cmath>
#include <cstdio>

namespace trifuse::sim {

std::vector<Problem> PressureSimOptions::validate() const {
  Problems p;
  p.require(atmospheric_pa > 50000 && atmospheric_pa < 120000, "atmospheric_pa",
            "must be in (50000, 120000) (got " + format_number(atmospheric_pa) + ")");
  p.require(gravity_mps2 > 9 && gravity_mps2 < 10.5, "gravity_mps2", "must be in (9, 10.5) (got " + format_number(gravity_mps2) + ")");
  p.require(port_side_coefficient >= -1 && port_side_coefficient <= 1, "port_side_coefficient",
            "must be in [-1, 1] (got " + format_number(port_side_coefficient) + ")");
  p.require(port_back_coefficient >= -1.5 && port_back_coefficient <= 1, "port_back_coefficient",
            "must be in [-1.5, 1] (got " + format_number(port_back_coefficient) + ")");
  p.require(turbulence_port_correlation >= 0 && turbulence_port_correlation <= 1, "turbulence_port_correlation",
            "must be in [0, 1] (got " + format_number(turbulence_port_correlation) + ")");
  p.require(offset_sd_pa >= 0, "offset_sd_pa", "must be >= 0 (got " + format_number(offset_sd_pa) + ")");
  p.require(drift_sd_pa >= 0, "drift_sd_pa", "must be >= 0 (got " + format_number(drift_sd_pa) + ")");
  p.require(drift_tau_s > 0, "drift_tau_s", "must be > 0 (got " + format_number(drift_tau_s) + ")");
  p.require(white_noise_pa >= 0, "white_noise_pa", "must be >= 0 (got " + format_number(white_noise_pa) + ")");
  p.require(quantization_pa >= 0, "quantization_pa", "must be >= 0 (0 = no quantization) (got " + format_number(quantization_pa) + ")");
  return p.take();
}

PressureArrayModel::PressureArrayModel(const PressureSimOptions& options, const WakeOptions& wake, const Water& water,
                                       const SensorRig& rig, Rng& rng)
    : options_(options), sample_period_s_(1.0 / rig.pressure_rate_hz), wake_(wake, water), water_(water),
      ports_(rig.pressure_ports) {
  const std::size_t n = ports_.size();
  offsets_pa_.resize(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) offsets_pa_[static_cast<Eigen::Index>(k)] = options_.offset_sd_pa * rng.normal();
  for (std::size_t k = 0; k < n; ++k) {
    drift_.emplace_back(options_.drift_sd_pa, options_.drift_tau_s, sample_period_s_);
    drift_.back().start(rng);
  }
  for (std::size_t k = 0; k <= n; ++k) {
    turbulence_.emplace_back(1.0, wake.turbulence_time_s, sample_period_s_);
    turbulence_.back().start(rng);
  }
}

double PressureArrayModel::port_coefficient(const Eigen::Vector3d& flow_dir, const Eigen::Vector3d& normal) const {
  // cos(theta) > 0: the flow comes at the port's face (moves against the outward normal).
  const double c = -flow_dir.dot(normal);
  const double s2 = std::max(0.0, 1.0 - c * c);
  if (c >= 0) return c * c + options_.port_side_coefficient * s2;
  return options_.port_side_coefficient * s2 + options_.port_back_coefficient * c * c;
}

Eigen::VectorXd PressureArrayModel::sample(const Scene& scene, const Eigen::Isometry3d& T_world_head,
                                           const std::array<ThrusterState, 2>& thrusters, double t_s, Rng& rng) {
  const bool on = thrusters[0].thrust_n != 0.0 || thrusters[1].thrust_n != 0.0;
  if (on && !running_) start_s_ = t_s;
  running_ = on;
  const double t_run = t_s - start_s_;

  const double rho = water_.density_kg_m3;
  const double surface_z = scene.pool().water_depth_m;

  const std::size_t n = ports_.size();
  const double common = turbulence_[n].step(rng);
  const double share = options_.turbulence_port_correlation;
  Eigen::VectorXd out(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const PressurePort& port = ports_[k];
    const Eigen::Vector3d P = T_world_head * port.position_head_m;
    const Eigen::Vector3d nrm = (T_world_head.linear() * port.facing_head).normalized();
    const double depth = surface_z - P.z();  // head heave arrives in T_world_head (HeadMotion)
    double p = options_.atmospheric_pa + rho * options_.gravity_mps2 * depth;

    const double g = std::sqrt(share) * common + std::sqrt(1.0 - share) * turbulence_[k].step(rng);
    if (on || water_.current_mps != 0.0) {
      const FlowSample fs = wake_.flow(P, scene, thrusters, on ? t_run : 0.0);
      const double U = fs.velocity_mps.norm();
      const double C = U > 1e-9 ? port_coefficient(fs.velocity_mps / U, nrm) : options_.port_side_coefficient;
      // Streamwise fluctuation on the mean speed: the port sees 0.5 rho C (U + u')^2.
      const double u = U + fs.turbulence_rms_mps * g;
      p += 0.5 * rho * C * u * u;
    }
    p += offsets_pa_[static_cast<Eigen::Index>(k)] + drift_[k].step(rng) + options_.white_noise_pa * rng.normal();
    if (options_.quantization_pa > 0) p = std::round(p / options_.quantization_pa) * options_.quantization_pa;
    out[static_cast<Eigen::Index>(k)] = p;
  }
  return out;
}

}  // namespace trifuse::sim
