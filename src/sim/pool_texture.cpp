#include "trifuse/sim/pool_texture.hpp"

#include <algorithm>
#include <cmath>

namespace trifuse::sim {

namespace {
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Integral of the grout indicator (grout occupies [0, g) of every period P) from 0 to u.
double grout_integral(double u, double period, double g) {
  const double n = std::floor(u / period);
  return n * g + std::clamp(u - n * period, 0.0, g);
}

// Share of [u - w/2, u + w/2] covered by grout.
double grout_coverage(double u, double period, double g, double w) {
  if (w < 1e-6) {
    const double r = u - std::floor(u / period) * period;
    return r < g ? 1.0 : 0.0;
  }
  w = std::min(w, 64.0 * period);
  return (grout_integral(u + 0.5 * w, period, g) - grout_integral(u - 0.5 * w, period, g)) / w;
}
}  // namespace

Eigen::Vector3d PoolTexture::albedo(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double footprint_m) const {
  double u, v;
  std::uint64_t face;
  if (std::abs(n.z()) > 0.5) {
    u = p.x(), v = p.y(), face = 1;
  } else if (std::abs(n.x()) > 0.5) {
    u = p.y(), v = p.z(), face = n.x() > 0 ? 2 : 3;
  } else {
    u = p.x(), v = p.z(), face = n.y() > 0 ? 4 : 5;
  }
  const double P = p_.tile_size_m;
  const double g = p_.grout_width_m;
  // Offset by half a grout so that grout lines are centred on tile boundaries.
  const double gu = grout_coverage(u + 0.5 * g, P, g, footprint_m);
  const double gv = grout_coverage(v + 0.5 * g, P, g, footprint_m);
  const double grout = 1.0 - (1.0 - gu) * (1.0 - gv);
  // Tile shade: the tile under the footprint centre (tiles are large against a footprint).
  const auto iu = static_cast<std::int64_t>(std::floor(u / P));
  const auto iv = static_cast<std::int64_t>(std::floor(v / P));
  const std::uint64_t h = mix(seed_ ^ mix(static_cast<std::uint64_t>(iu) * 0x9E37ull ^
                                          (static_cast<std::uint64_t>(iv) << 21) ^ (face << 42)));
  const double shade = 1.0 + p_.tile_variation * (2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0);
  return (1.0 - grout) * shade * p_.tile_rgb + grout * p_.grout_rgb;
}

}  // namespace trifuse::sim
