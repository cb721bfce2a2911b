#include "trifuse/sim/caustic_map.hpp"

#include <algorithm>
#include <cmath>

namespace trifuse::sim {

namespace {
constexpr double kG = 9.81;                 // [m/s^2]
constexpr double kSurfaceTension = 0.0728;  // water-air at 20 C [N/m]
constexpr double kRho = 998.0;
constexpr double kRefractiveIndex = 1.333;
}  // namespace

CausticMap::CausticMap(double size_x_m, double size_y_m, double texel_m, double wavelength_m, double slope_rms,
                       int waves, double speed_factor, Rng& rng)
    : texel_(texel_m) {
  nx_ = std::max(2, static_cast<int>(std::ceil(size_x_m / texel_m)) + 1);
  ny_ = std::max(2, static_cast<int>(std::ceil(size_y_m / texel_m)) + 1);
  const double slope_each = slope_rms * std::sqrt(2.0 / std::max(1, waves));
  for (int i = 0; i < waves; ++i) {
    const double lambda = wavelength_m * std::exp(rng.uniform(-0.4, 0.4));
    const double k = 2.0 * M_PI / lambda;
    const double dir = rng.uniform(0.0, 2.0 * M_PI);
    Wave w;
    w.kx = k * std::cos(dir);
    w.ky = k * std::sin(dir);
    w.amplitude = slope_each / k;
    w.omega = speed_factor * std::sqrt(kG * k + kSurfaceTension / kRho * k * k * k);
    w.phase = rng.uniform(0.0, 2.0 * M_PI);
    waves_.push_back(w);
  }
  hxx_.assign(static_cast<std::size_t>(nx_ * ny_), 0.f);
  hxy_ = hxx_;
  hyy_ = hxx_;
}

void CausticMap::update(double t_s) {
  if (t_s == t_) return;
  t_ = t_s;
  std::fill(hxx_.begin(), hxx_.end(), 0.f);
  std::fill(hxy_.begin(), hxy_.end(), 0.f);
  std::fill(hyy_.begin(), hyy_.end(), 0.f);
  std::vector<double> ca(static_cast<std::size_t>(nx_)), sa(ca.size()), cb(static_cast<std::size_t>(ny_)), sb(cb.size());
  for (const Wave& w : waves_) {
    // H = -a k k^T cos(kx x + ky y - w t + phi); cos(A + B) = cosA cosB - sinA sinB.
    for (int i = 0; i < nx_; ++i) {
      const double a = w.kx * i * texel_;
      ca[i] = std::cos(a);
      sa[i] = std::sin(a);
    }
    for (int j = 0; j < ny_; ++j) {
      const double b = w.ky * j * texel_ - w.omega * t_s + w.phase;
      cb[j] = std::cos(b);
      sb[j] = std::sin(b);
    }
    const float cxx = static_cast<float>(-w.amplitude * w.kx * w.kx);
    const float cxy = static_cast<float>(-w.amplitude * w.kx * w.ky);
    const float cyy = static_cast<float>(-w.amplitude * w.ky * w.ky);
    for (int j = 0; j < ny_; ++j) {
      float* pxx = &hxx_[static_cast<std::size_t>(j * nx_)];
      float* pxy = &hxy_[static_cast<std::size_t>(j * nx_)];
      float* pyy = &hyy_[static_cast<std::size_t>(j * nx_)];
      for (int i = 0; i < nx_; ++i) {
        const float c = static_cast<float>(ca[i] * cb[j] - sa[i] * sb[j]);
        pxx[i] += cxx * c;
        pxy[i] += cxy * c;
        pyy[i] += cyy * c;
      }
    }
  }
}

CausticMap::Sample CausticMap::locate(float x_m, float y_m, float depth_m) const {
  const float fx = std::clamp(x_m / static_cast<float>(texel_), 0.f, static_cast<float>(nx_ - 1) - 1e-3f);
  const float fy = std::clamp(y_m / static_cast<float>(texel_), 0.f, static_cast<float>(ny_ - 1) - 1e-3f);
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  Sample s;
  s.cell = static_cast<std::uint32_t>(j * nx_ + i);
  s.fu = fx - static_cast<float>(i);
  s.fv = fy - static_cast<float>(j);
  s.lever_m = std::max(0.f, depth_m) * static_cast<float>(1.0 - 1.0 / kRefractiveIndex);
  return s;
}

float CausticMap::gain(float x_m, float y_m, float depth_m, float max_gain) const {
  return gain(locate(x_m, y_m, depth_m), max_gain);
}

}  // namespace trifuse::sim
