#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

Water Water::pool() { return Water{}; }

Water Water::river() {
  Water w;
  w.name = "river";
  w.beta_d_per_m = Eigen::Vector3d(4.0, 4.5, 7.0);  // black-disc visibility about 1 m
  w.beta_b_per_m = Eigen::Vector3d(3.5, 4.0, 6.0);
  w.b_inf_rgb = Eigen::Vector3d(0.29, 0.40, 0.26);  // OceanSim river preset
  w.forward_scatter_px_per_m = 1.5;
  w.range_multiplier_min = 0.7;
  w.range_multiplier_max = 1.3;
  w.caustic_strength = 0.15;
  w.particle_density_per_m3 = 3000.0;
  w.temperature_c = 15.0;
  w.current_mps = 0.3;
  w.current_turbulence = 0.10;
  w.head_heave_amplitude_m = 0.01;
  w.head_heave_period_s = 2.5;
  return w;
}

std::vector<Problem> Water::validate() const {
  Problems p;
  p.require(beta_d_per_m.minCoeff() >= 0, "beta_d_per_m", "must be >= 0");
  p.require(beta_b_per_m.minCoeff() >= 0, "beta_b_per_m", "must be >= 0");
  p.require(b_inf_rgb.minCoeff() >= 0 && b_inf_rgb.maxCoeff() <= 1, "b_inf_rgb", "must be in [0, 1]");
  p.require(range_multiplier_min > 0 && range_multiplier_min <= range_multiplier_max, "range_multiplier_min",
            "must be > 0 and <= range_multiplier_max");
  p.require(caustic_strength >= 0 && caustic_strength <= 1, "caustic_strength", "must be in [0, 1]");
  p.require(particle_density_per_m3 >= 0, "particle_density_per_m3", "must be >= 0");
  p.require(temperature_c > -2 && temperature_c < 40, "temperature_c", "must be in (-2, 40)");
  p.require(density_kg_m3 > 900 && density_kg_m3 < 1100, "density_kg_m3", "must be in (900, 1100)");
  p.require(current_turbulence >= 0, "current_turbulence", "must be >= 0");
  p.require(head_heave_period_s > 0, "head_heave_period_s", "must be > 0");
  return p.take();
}

}  // namespace trifuse::sim
