#include "trifuse/learned/residual_calibration.hpp"

#include <algorithm>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {

namespace {

Eigen::Matrix2d second_moment(const std::vector<const Residual*>& rs, double floor_sigma_m) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity() * floor_sigma_m * floor_sigma_m;
  if (rs.empty()) return m;
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  for (const Residual* r : rs) {
    const Eigen::Vector2d e = r->predicted_m - r->truth_m;
    s += e * e.transpose();
  }
  return m + s / static_cast<double>(rs.size());
}

std::size_t band_of(const std::vector<double>& upper, double y) {
  return static_cast<std::size_t>(std::upper_bound(upper.begin(), upper.end(), y) - upper.begin());
}

}  // namespace

ResidualCalibration ResidualCalibration::fit(const std::vector<Residual>& residuals, std::vector<double> upper,
                                             std::size_t min_per_band, double floor_sigma_m, double min_sigma_d) {
  std::sort(upper.begin(), upper.end());
  ResidualCalibration c;
  c.band_upper_y_m = upper;
  std::vector<std::vector<const Residual*>> bands(upper.size() + 1);
  std::vector<const Residual*> all;
  double d2 = 0;
  for (const Residual& r : residuals) {
    if (!r.predicted_m.allFinite() || !r.truth_m.allFinite()) continue;
    bands[band_of(upper, r.predicted_m.y())].push_back(&r);
    all.push_back(&r);
    d2 += (r.d_predicted - r.d_truth) * (r.d_predicted - r.d_truth);
  }
  const Eigen::Matrix2d pooled = second_moment(all, floor_sigma_m);
  for (const auto& b : bands) {
    c.covariance_m2.push_back(b.size() >= min_per_band ? second_moment(b, floor_sigma_m) : pooled);
    c.band_count.push_back(b.size() >= min_per_band ? b.size() : all.size());
  }
  c.sigma_d = all.empty() ? 0.5 : std::max(min_sigma_d, std::sqrt(d2 / static_cast<double>(all.size())));
  return c;
}

const Eigen::Matrix2d& ResidualCalibration::covariance_at(double y) const {
  return covariance_m2[std::min(band_of(band_upper_y_m, y), covariance_m2.size() - 1)];
}

std::array<double, 3> ResidualCalibration::direction_prob(double d) const {
  std::array<double, 3> p{};
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double z = (d - 0.5 * k) / sigma_d;
    p[static_cast<std::size_t>(k)] = std::exp(-0.5 * z * z);
    sum += p[static_cast<std::size_t>(k)];
  }
  if (!(sum > 0) || !std::isfinite(sum)) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (double& v : p) v /= sum;
  return p;
}

std::string ResidualCalibration::to_yaml() const {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "band_upper_y_m" << YAML::Flow << band_upper_y_m;
  out << YAML::Key << "bands" << YAML::BeginSeq;
  for (std::size_t b = 0; b < covariance_m2.size(); ++b) {
    const Eigen::Matrix2d& m = covariance_m2[b];
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "count" << YAML::Value << band_count[b] << YAML::Key << "xx"
        << m(0, 0) << YAML::Key << "xy" << m(0, 1) << YAML::Key << "yy" << m(1, 1) << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "sigma_d" << YAML::Value << sigma_d << YAML::EndMap;
  return out.c_str();
}

ResidualCalibration ResidualCalibration::from_yaml(const std::string& text, const std::string& what) {
  try {
    const YAML::Node n = YAML::Load(text);
    ResidualCalibration c;
    c.band_upper_y_m = n["band_upper_y_m"].as<std::vector<double>>();
    for (const auto& b : n["bands"]) {
      Eigen::Matrix2d m;
      m << b["xx"].as<double>(), b["xy"].as<double>(), b["xy"].as<double>(), b["yy"].as<double>();
      c.covariance_m2.push_back(m);
      c.band_count.push_back(b["count"].as<std::size_t>());
    }
    c.sigma_d = n["sigma_d"].as<double>();
    if (c.covariance_m2.size() != c.band_upper_y_m.size() + 1 || !(c.sigma_d > 0))
      throw ModelError(what + ": calibration has " + std::to_string(c.covariance_m2.size()) + " bands for " +
                       std::to_string(c.band_upper_y_m.size()) + " edges");
    return c;
  } catch (const YAML::Exception& e) {
    throw ModelError(what + ": calibration is not readable: " + e.what());
  }
}

}  // namespace trifuse::learned
