#include "trifuse/eval/case_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trifuse::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  const double lo = *std::max_element(v.begin(), mid);
  return 0.5 * (lo + hi);
}

double robust_sigma(const std::vector<double>& readings, double window_m) {
  const double m = median(readings);
  std::vector<double> dev;
  for (double r : readings)
    if (std::abs(r - m) <= window_m) dev.push_back(std::abs(r - m));
  if (dev.size() < 5) return kNaN;
  return 1.4826 * median(dev);
}

}  // namespace

CaseNoise measure_case_noise(const data::CaseReader& c, std::size_t rangers, std::size_t ports, double window_m) {
  CaseNoise n;
  std::vector<std::vector<double>> per(rangers);
  for (const auto& row : c.acoustic())
    if (row.sensor >= 0 && static_cast<std::size_t>(row.sensor) < rangers && std::isfinite(row.range_m))
      per[static_cast<std::size_t>(row.sensor)].push_back(row.range_m);
  n.range_sigma_m.resize(static_cast<Eigen::Index>(rangers));
  for (std::size_t i = 0; i < rangers; ++i) n.range_sigma_m[static_cast<Eigen::Index>(i)] = robust_sigma(per[i], window_m);

  Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ports));
  Eigen::VectorXd sum2 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ports));
  std::size_t count = 0;
  for (const auto& row : c.pressure()) {
    if (!row.still || row.p_abs_pa.size() != static_cast<Eigen::Index>(ports)) continue;
    sum += row.p_abs_pa;
    ++count;
  }
  n.still_sd_pa = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(ports), kNaN);
  if (count < 2) return n;
  const Eigen::VectorXd mean = sum / static_cast<double>(count);
  for (const auto& row : c.pressure())
    if (row.still && row.p_abs_pa.size() == static_cast<Eigen::Index>(ports))
      sum2 += (row.p_abs_pa - mean).cwiseAbs2();
  n.still_sd_pa = (sum2 / static_cast<double>(count - 1)).cwiseSqrt();
  return n;
}

}  // namespace trifuse::eval
