#include "wake_features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trifuse/core/sensor_health.hpp"

namespace trifuse::geometry::wake {

std::string broken_port(const Eigen::MatrixXd& p, const WakeFitOptions& o) {
  return pressure_port_fault(p, o.max_plausible_pa, o.stuck_run_samples);
}

std::string window_features(const PressureWindow& window, std::size_t port_count, const WakeFitOptions& o,
                            WindowFeatures& out) {
  const int min_samples = o.min_samples;
  const Eigen::MatrixXd& p = window.p_rel_pa;
  if (p.rows() == 0 || p.cols() == 0) return "empty pressure window";
  if (static_cast<std::size_t>(p.rows()) != port_count)
    return "pressure window has " + std::to_string(p.rows()) + " ports, the rig " + std::to_string(port_count);
  if (p.cols() < std::max(min_samples, 2))
    return "pressure window has " + std::to_string(p.cols()) + " samples, at least " +
           std::to_string(std::max(min_samples, 2)) + " needed";
  if (!p.allFinite()) return "pressure window holds NaN or infinite samples";
  if (!std::isfinite(window.period_s) || window.period_s <= 0) return "pressure window period is not positive";
  if (std::string broken = broken_port(p, o); !broken.empty()) return broken;
  const Eigen::Index n = p.cols();
  out.mean_pa = p.rowwise().mean();
  const Eigen::MatrixXd diff = p.rightCols(n - 1) - p.leftCols(n - 1);
  out.fluct_pa = (diff.array().square().rowwise().sum() / (2.0 * static_cast<double>(n - 1))).sqrt();
  out.var_pa2 = (p.colwise() - out.mean_pa).array().square().rowwise().sum() / static_cast<double>(n - 1);
  return {};
}

double detection_statistic(const WindowFeatures& f, const WakeNoise& noise, bool with_variance) {
  const double zm = f.mean_of_ports_pa() / noise.ports_mean_sd_pa;
  const double zf = (f.fluct2_of_ports_pa2() - noise.ports_fluct2_pa2) / noise.ports_fluct2_sd_pa2;
  const double a = std::max(0.0, zm), b = std::max(0.0, zf);
  if (!with_variance) return a * a + b * b;
  const double zv = (f.var_of_ports_pa2() - noise.ports_var_pa2) / noise.ports_var_sd_pa2;
  const double c = std::max(0.0, zv);
  return a * a + b * b + c * c;
}

double chi2_survival(double t, int k) {
  if (!(t > 0)) return 1.0;
  const double x = 0.5 * t;
  // Even k: e^-x sum_{j < k/2} x^j / j!. Odd k: erfc(sqrt x) + e^-x sum_{j=1}^{(k-1)/2} x^(j-1/2) / Gamma(j+1/2).
  double sum = 0.0;
  if (k % 2 == 0) {
    double term = 1.0;
    for (int j = 0; j < k / 2; ++j) sum += term, term *= x / (j + 1);
    return std::exp(-x) * sum;
  }
  double term = std::sqrt(x) / std::tgamma(1.5);
  for (int j = 1; j <= (k - 1) / 2; ++j) sum += term, term *= x / (j + 0.5);
  return std::erfc(std::sqrt(x)) + std::exp(-x) * sum;
}

double detection_threshold(double alpha, int components) {
  const int m = std::max(1, components);
  auto tail = [m](double t) {
    double p = 0.0, binom = 1.0;  // C(m, k)
    for (int k = 1; k <= m; ++k) {
      binom *= static_cast<double>(m - k + 1) / k;
      p += binom * chi2_survival(t, k);
    }
    return p / std::pow(2.0, m);
  };
  double lo = 0.0, hi = 200.0;  // tail() decreases from 1 - 2^-m at 0
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tail(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

namespace {

// Median and the SD a Gaussian with that median absolute deviation has.
std::pair<double, double> median_sd(const std::vector<double>& v) {
  const double m = median(v);
  std::vector<double> dev(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) dev[i] = std::abs(v[i] - m);
  return {m, 1.4826 * median(dev)};
}

}  // namespace

WakeNoise robust_noise(const std::vector<WindowFeatures>& windows) {
  if (windows.size() < 8) throw std::invalid_argument("robust_noise: need at least 8 windows");
  std::vector<double> port_mean, ports_mean, fluct, ports_fluct2, ports_var;
  for (const auto& w : windows) {
    for (Eigen::Index k = 0; k < w.mean_pa.size(); ++k) {
      port_mean.push_back(w.mean_pa[k]);
      fluct.push_back(w.fluct_pa[k]);
    }
    ports_mean.push_back(w.mean_of_ports_pa());
    ports_fluct2.push_back(w.fluct2_of_ports_pa2());
    ports_var.push_back(w.var_of_ports_pa2());
  }
  WakeNoise n;
  // The still-water mean is zero by construction (baseline removed): spread about zero.
  std::vector<double> abs_mean(port_mean.size()), abs_ports(ports_mean.size());
  for (std::size_t i = 0; i < port_mean.size(); ++i) abs_mean[i] = std::abs(port_mean[i]);
  for (std::size_t i = 0; i < ports_mean.size(); ++i) abs_ports[i] = std::abs(ports_mean[i]);
  n.port_mean_sd_pa = 1.4826 * median(abs_mean);
  n.ports_mean_sd_pa = 1.4826 * median(abs_ports);
  std::tie(n.still_fluct_pa, n.fluct_sd_pa) = median_sd(fluct);
  std::tie(n.ports_fluct2_pa2, n.ports_fluct2_sd_pa2) = median_sd(ports_fluct2);
  std::tie(n.ports_var_pa2, n.ports_var_sd_pa2) = median_sd(ports_var);
  return n;
}

}  // namespace trifuse::geometry::wake
