// Water: the medium's optical, acoustic and flow properties. Presets `pool` and `river` carry
// the numbers of docs/simulator.md; every field is a config key.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/problem.hpp"

namespace trifuse::sim {

struct Water {
  std::string name = "pool";
  // Optics (Akkaynak & Treibitz revised model), channels in R, G, B order.
  Eigen::Vector3d beta_d_per_m = Eigen::Vector3d(0.9, 0.7, 1.0);  ///< direct-signal attenuation
  Eigen::Vector3d beta_b_per_m = Eigen::Vector3d(0.8, 0.6, 0.9);  ///< backscatter coefficient
  Eigen::Vector3d b_inf_rgb = Eigen::Vector3d(0.16, 0.36, 0.40);  ///< veiling light, 0..1
  double forward_scatter_px_per_m = 0.0;  ///< blur sigma grows with range (river: > 0)
  double range_multiplier_min = 1.0;      ///< non-uniform water: z scaled by a smooth random field
  double range_multiplier_max = 1.0;
  double caustic_strength = 0.35;         ///< surface caustics on floor and walls, 0..1
  double particle_density_per_m3 = 400.0; ///< suspended particles (marine snow)
  // Acoustics and flow.
  double temperature_c = 20.0;
  double density_kg_m3 = 998.0;
  double current_mps = 0.0;               ///< mean current along -y (toward the follower)
  double current_turbulence = 0.0;        ///< turbulence intensity of the current
  double head_heave_amplitude_m = 0.0;    ///< vertical oscillation of the head (river waves)
  double head_heave_period_s = 2.5;

  /// Speed of sound: 1482 m/s at 20 C, +0.2 % per kelvin (Medwin's slope near 20 C).
  double sound_speed_mps() const { return 1482.0 * (1.0 + 0.002 * (temperature_c - 20.0)); }

  static Water pool();
  static Water river();

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("name", name);
    v("beta_d_per_m", beta_d_per_m, "direct attenuation per channel (R, G, B) [1/m]");
    v("beta_b_per_m", beta_b_per_m, "backscatter coefficient per channel [1/m]");
    v("b_inf_rgb", b_inf_rgb, "veiling light (backscatter at infinity), 0..1 per channel");
    v("forward_scatter_px_per_m", forward_scatter_px_per_m, "forward-scatter blur sigma per metre of range [px/m]");
    v("range_multiplier_min", range_multiplier_min, "non-uniform water: lower bound of the range multiplier");
    v("range_multiplier_max", range_multiplier_max, "non-uniform water: upper bound of the range multiplier");
    v("caustic_strength", caustic_strength, "surface caustics on floor and walls, 0..1");
    v("particle_density_per_m3", particle_density_per_m3, "suspended particles per cubic metre");
    v("temperature_c", temperature_c, "water temperature [C] (sets the speed of sound)");
    v("density_kg_m3", density_kg_m3);
    v("current_mps", current_mps, "mean current along -y [m/s]");
    v("current_turbulence", current_turbulence, "turbulence intensity of the current");
    v("head_heave_amplitude_m", head_heave_amplitude_m, "vertical oscillation of the sensing head [m]");
    v("head_heave_period_s", head_heave_period_s);
  }
};

}  // namespace trifuse::sim
