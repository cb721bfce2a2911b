// CausticMap: the focusing of direct light by surface ripples, as a per-frame map over the pool.
//
// The surface is a sum of ripple trains h(x, t) = sum_k a_k cos(k_k . x - w_k t + phi_k) with the
// capillary-gravity dispersion w^2 = g k + (sigma / rho) k^3. A ray refracted at a surface point
// is tilted by about (1 - 1/n) grad h (small slopes), so a bundle arriving at depth d has the
// Jacobian J = I - d (1 - 1/n) H (H the Hessian of h) and its irradiance gain is 1 / |det J|
// (first-order geometric optics; the gain is read at the source point, the lateral shift of the
// pattern is ignored). The map stores H on a grid; gain(x, y, depth) evaluates det J per pixel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "trifuse/sim/random.hpp"

namespace trifuse::sim {

class CausticMap {
 public:
  /// Ripples drawn from `rng`: `waves` trains around `wavelength_m`, RMS slope `slope_rms`.
  CausticMap(double size_x_m, double size_y_m, double texel_m, double wavelength_m, double slope_rms, int waves,
             double speed_factor, Rng& rng);

  /// Recomputes the Hessian grid for time t_s (no-op when t_s did not change).
  void update(double t_s);
  /// Focusing gain of the direct light at (x, y) for a receiver `depth_m` below the surface:
  /// 1 / |det J| clamped to [0, max_gain]. Mean about 1 over the pool.
  float gain(float x_m, float y_m, float depth_m, float max_gain) const;

  /// A receiver point resolved to its grid cell once (static geometry), for fast per-frame gains.
  struct Sample {
    std::uint32_t cell;  ///< index of the lower-left grid node
    float fu, fv;        ///< bilinear weights inside the cell
    float lever_m;       ///< depth * (1 - 1/n)
  };
  Sample locate(float x_m, float y_m, float depth_m) const;
  float gain(const Sample& s, float max_gain) const {
    const std::size_t k00 = s.cell, k10 = k00 + 1, k01 = k00 + static_cast<std::size_t>(nx_), k11 = k01 + 1;
    const float w00 = (1 - s.fu) * (1 - s.fv), w10 = s.fu * (1 - s.fv), w01 = (1 - s.fu) * s.fv, w11 = s.fu * s.fv;
    const float hxx = w00 * hxx_[k00] + w10 * hxx_[k10] + w01 * hxx_[k01] + w11 * hxx_[k11];
    const float hxy = w00 * hxy_[k00] + w10 * hxy_[k10] + w01 * hxy_[k01] + w11 * hxy_[k11];
    const float hyy = w00 * hyy_[k00] + w10 * hyy_[k10] + w01 * hyy_[k01] + w11 * hyy_[k11];
    const float a = 1.f - s.lever_m * hxx, b = 1.f - s.lever_m * hyy, c = s.lever_m * hxy;
    const float det = std::abs(a * b - c * c);
    return 1.f / std::max(det, 1.f / max_gain);
  }

 private:
  struct Wave {
    double kx, ky, amplitude, omega, phase;
  };
  int nx_, ny_;
  double texel_;
  std::vector<Wave> waves_;
  std::vector<float> hxx_, hxy_, hyy_;
  double t_ = -1e300;
};

}  // namespace trifuse::sim
