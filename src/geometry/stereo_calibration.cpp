#include "stereo_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "trifuse/core/coverage.hpp"

namespace trifuse::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<double, 3> kHeadingRad = {kPi / 4, 0.0, -kPi / 4};  // L, S, R
constexpr int kMinSamplesPerAction = 8;

int action_index(Direction d) { return static_cast<int>(d); }

// Reference point minus centroid in the camera's horizontal (lateral, depth) frame.
Eigen::Vector2d offset_of(const ClusterMeasurement& m, const GroundTruth& t) {
  const Eigen::Vector2d r = Eigen::Vector2d(t.x_m, t.y_m) - m.centroid_world_m.head<2>();
  return {r.dot(m.lateral_world), r.dot(m.depth_world)};
}

// Least squares offset = a + b z over `rows` (two passes: the second without the residuals
// beyond 3 robust SDs of the first, so a wrong cluster does not bend the line). The slope is
// ridge-regularised toward 0 (as if 0.02 m^2 of depth variance backed it), so a split whose
// depths barely vary (one grid row) gives a constant offset, not a wild extrapolation.
void fit_offset_line(const std::vector<const CalibrationSample*>& rows, Eigen::Vector2d& a, Eigen::Vector2d& b) {
  std::vector<char> keep(rows.size(), 1);
  for (int pass = 0; pass < 2; ++pass) {
    double n = 0, zbar = 0;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (keep[i]) n += 1, zbar += rows[i]->cluster.depth_m;
    zbar /= std::max(1.0, n);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero(), cov_zr = Eigen::Vector2d::Zero();
    double var_z = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!keep[i]) continue;
      const double dz = rows[i]->cluster.depth_m - zbar;
      const Eigen::Vector2d r = offset_of(rows[i]->cluster, rows[i]->truth);
      mean += r;
      cov_zr += dz * r;
      var_z += dz * dz;
    }
    mean /= std::max(1.0, n);
    b = cov_zr / (var_z + 0.02 * n + 1e-12);
    a = mean - b * zbar;
    std::vector<double> res(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
      res[i] = (offset_of(rows[i]->cluster, rows[i]->truth) - a - b * rows[i]->cluster.depth_m).norm();
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = 3.0 * 1.4826 * sorted[sorted.size() / 2] + 1e-3;
    for (std::size_t i = 0; i < rows.size(); ++i) keep[i] = res[i] <= limit;
  }
}

// Mean offset and the spread of the per-action offsets under the posterior.
void mixture_offset(const ClusterMeasurement& m, const StereoCalibration& c, const std::array<double, 3>& p,
                    Eigen::Vector2d& mean, Eigen::Matrix2d& spread) {
  std::array<Eigen::Vector2d, 3> o;
  mean.setZero();
  for (int k = 0; k < 3; ++k) {
    o[k] = c.offset_a_m[k] + c.offset_b[k] * m.depth_m;
    mean += p[k] * o[k];
  }
  spread.setZero();
  for (int k = 0; k < 3; ++k) spread += p[k] * (o[k] - mean) * (o[k] - mean).transpose();
}

// Covariance in the (lateral, depth) frame under sigmas and scale, with the mixture spread and,
// for a cluster cut by the image border, the truncation term.
Eigen::Matrix2d total_lat_depth(const ClusterMeasurement& m, double sd, double sp, double sm, double st,
                                double scale, const Eigen::Matrix2d& spread) {
  Eigen::Matrix2d S = stereo_error_lat_depth(m, sd, sp, sm);
  if (m.touches_left || m.touches_right) S += st * st * Eigen::Matrix2d::Identity();
  return scale * S + spread;
}

struct Residual {
  const ClusterMeasurement* m;
  Eigen::Vector2d r;  // truth minus prediction (lateral, depth)
  Eigen::Matrix2d spread;
};

double negative_log_likelihood(const std::vector<Residual>& rs, double sd, double sp, double sm, double st) {
  double nll = 0;
  for (const auto& x : rs) {
    const Eigen::Matrix2d S = total_lat_depth(*x.m, sd, sp, sm, st, 1.0, x.spread);
    nll += std::log(S.determinant()) + x.r.dot(S.ldlt().solve(x.r));
  }
  return nll;
}

// Coordinate search of the four sigmas in log space (deterministic, a few hundred evaluations).
void fit_sigmas(const std::vector<Residual>& rs, StereoCalibration& c) {
  std::array<double, 4> s = {c.disparity_sigma_px, c.lateral_sigma_px, c.model_sigma_m, c.truncated_sigma_m};
  double best = negative_log_likelihood(rs, s[0], s[1], s[2], s[3]);
  for (double step = 2.0; step > 1.01; step = std::sqrt(step)) {
    for (int round = 0; round < 8; ++round) {
      bool moved = false;
      for (int k = 0; k < 4; ++k)
        for (double f : {step, 1.0 / step}) {
          auto t = s;
          t[k] = std::clamp(t[k] * f, 1e-4, 50.0);
          const double v = negative_log_likelihood(rs, t[0], t[1], t[2], t[3]);
          if (v < best) {
            best = v;
            s = t;
            moved = true;
          }
        }
      if (!moved) break;
    }
  }
  c.disparity_sigma_px = s[0];
  c.lateral_sigma_px = s[1];
  c.model_sigma_m = s[2];
  c.truncated_sigma_m = s[3];
}

// Per action, the robust mean (median) and SD (1.4826 MAD, at least 0.03 rad) of the post angle,
// and the share of angles beyond 4 SDs of every action's mean.
void fit_post_model(const std::vector<const CalibrationSample*>& leader, StereoCalibration& c) {
  std::array<std::vector<double>, 3> angles;
  for (const auto* s : leader)
    if (s->cluster.posts) angles[action_index(s->truth.direction)].push_back(s->cluster.posts->angle_rad);
  for (int k = 0; k < 3; ++k) {
    auto& a = angles[k];
    if (static_cast<int>(a.size()) < kMinSamplesPerAction) continue;
    std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
    const double med = a[a.size() / 2];
    std::vector<double> dev;
    for (double x : a) dev.push_back(std::abs(x - med));
    std::nth_element(dev.begin(), dev.begin() + dev.size() / 2, dev.end());
    c.post_angle_mean_rad[k] = med;
    c.post_angle_sd_rad[k] = std::max(0.03, 1.4826 * dev[dev.size() / 2]);
  }
  int n = 0, outliers = 0;
  for (int k = 0; k < 3; ++k)
    for (double x : angles[k]) {
      ++n;
      bool explained = false;
      for (int j = 0; j < 3; ++j) explained |= std::abs(x - c.post_angle_mean_rad[j]) <= 4 * c.post_angle_sd_rad[j];
      outliers += explained ? 0 : 1;
    }
  if (n >= 3 * kMinSamplesPerAction) c.post_outlier_share = std::clamp((outliers + 1.0) / (n + 2.0), 0.01, 0.5);
}

}  // namespace

StereoCalibration StereoCalibration::defaults(const StereoErrorModelOptions& o) {
  StereoCalibration c;
  // Ideal shapes: S shows the tail disc (spread across the line of sight), L and R a flank
  // along the hull's axis at +-45 deg.
  c.feature_mean = {Eigen::Vector4d(0.0, -0.5, 0.0, 0.0), Eigen::Vector4d(0.5, 0.0, 0.0, 0.0),
                    Eigen::Vector4d(0.0, 0.5, 0.0, 0.0)};
  for (int k = 0; k < 3; ++k) {
    c.offset_a_m[k].setZero();
    c.offset_b[k].setZero();
    c.feature_cov[k] = Eigen::Vector4d(0.1, 0.1, 1.0, 0.1).asDiagonal();
  }
  for (int k = 0; k < 3; ++k) {
    c.post_angle_mean_rad[k] = kHeadingRad[k];
    c.post_angle_sd_rad[k] = 0.2;
  }
  c.disparity_sigma_px = o.disparity_sigma_px;
  c.lateral_sigma_px = o.lateral_sigma_px;
  c.model_sigma_m = o.model_sigma_m;
  return c;
}

Eigen::Vector4d orientation_features(const ClusterMeasurement& m) {
  const Eigen::Matrix2d& C = m.cov_lat_depth_m2;
  const double tr = C(0, 0) + C(1, 1);
  const double width = m.lateral_max_m - m.lateral_min_m;
  if (!(tr > 1e-12) || !(width > 1e-6)) return Eigen::Vector4d::Zero();
  const double middle = 0.5 * (m.lateral_min_m + m.lateral_max_m);
  return {(C(0, 0) - C(1, 1)) / tr, 2.0 * C(0, 1) / tr, std::clamp(m.lateral_skew, -3.0, 3.0), -middle / width};
}

std::array<double, 3> post_direction_posterior(double angle_rad, const StereoCalibration& c) {
  std::array<double, 3> p{};
  double sum = 0;
  const double floor = c.post_outlier_share / kPi;  // a wrong pair: uniform over (-pi/2, pi/2]
  for (int k = 0; k < 3; ++k) {
    const double z = (angle_rad - c.post_angle_mean_rad[k]) / c.post_angle_sd_rad[k];
    p[k] = (1 - c.post_outlier_share) * std::exp(-0.5 * z * z) / (std::sqrt(2 * kPi) * c.post_angle_sd_rad[k]) + floor;
    sum += p[k];
  }
  for (double& x : p) x /= sum;
  return p;
}

std::array<double, 3> direction_posterior(const ClusterMeasurement& m, const StereoCalibration& c) {
  if (m.posts) return post_direction_posterior(m.posts->angle_rad, c);
  const Eigen::Vector4d f = orientation_features(m);
  std::array<double, 3> logl{};
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector4d d = f - c.feature_mean[k];
    logl[k] = -0.5 * (d.dot(c.feature_cov[k].ldlt().solve(d)) + std::log(c.feature_cov[k].determinant()));
    best = std::max(best, logl[k]);
  }
  std::array<double, 3> p{};
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += (p[k] = std::exp(logl[k] - best) + 1e-3);
  for (double& x : p) x /= sum;
  return p;
}

Eigen::Matrix2d stereo_error_lat_depth(const ClusterMeasurement& m, double sd, double sp, double sm) {
  const double z = m.depth_m;
  const double lat = z * sp / m.focal_px;
  const double dep = z * z * sd / (m.focal_px * m.baseline_m);
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  S(0, 0) = lat * lat + sm * sm;
  S(1, 1) = dep * dep + sm * sm;
  return S;
}

Estimate estimate_from_cluster(const ClusterMeasurement& m, const StereoCalibration& c) {
  Estimate e;
  e.valid = true;
  e.direction_prob = direction_posterior(m, c);
  Eigen::Vector2d off;
  Eigen::Matrix2d spread;
  mixture_offset(m, c, e.direction_prob, off, spread);
  Eigen::Matrix2d A;  // (lateral, depth) -> world xy
  A.col(0) = m.lateral_world;
  A.col(1) = m.depth_world;
  e.position_world_m = m.centroid_world_m.head<2>() + A * off;
  const Eigen::Matrix2d S = total_lat_depth(m, c.disparity_sigma_px, c.lateral_sigma_px, c.model_sigma_m,
                                            c.truncated_sigma_m, c.scale, spread);
  const Eigen::Matrix2d W = A * S * A.transpose();
  e.covariance_m2 = 0.5 * (W + W.transpose());
  e.d = 0.5 * e.direction_prob[1] + e.direction_prob[2];
  double h = 0;
  for (int k = 0; k < 3; ++k) h += e.direction_prob[k] * kHeadingRad[k];
  e.heading_rad = m.posts ? m.posts->angle_rad : h;  // the post pair measures it directly
  return e;
}

StereoCalibration calibrate_stereo(const std::vector<CalibrationSample>& samples, const StereoErrorModelOptions& o) {
  StereoCalibration c = StereoCalibration::defaults(o);
  // The model is learnt from the clusters that are the leader (within the gate of the truth);
  // offsets and shapes from the whole ones (not cut by the image border).
  std::vector<const CalibrationSample*> leader;
  std::array<std::vector<const CalibrationSample*>, 3> by_action;
  for (const auto& s : samples) {
    if ((Eigen::Vector2d(s.truth.x_m, s.truth.y_m) - s.cluster.centroid_world_m.head<2>()).norm() > o.fit_gate_m)
      continue;
    leader.push_back(&s);
    if (!s.cluster.touches_left && !s.cluster.touches_right)
      by_action[action_index(s.truth.direction)].push_back(&s);
  }
  for (int k = 0; k < 3; ++k) {
    const auto& rows = by_action[k];
    if (static_cast<int>(rows.size()) < kMinSamplesPerAction) continue;
    fit_offset_line(rows, c.offset_a_m[k], c.offset_b[k]);
    Eigen::Vector4d mean = Eigen::Vector4d::Zero();
    for (const auto* s : rows) mean += orientation_features(s->cluster);
    mean /= static_cast<double>(rows.size());
    Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
    for (const auto* s : rows) {
      const Eigen::Vector4d d = orientation_features(s->cluster) - mean;
      cov += d * d.transpose();
    }
    c.feature_mean[k] = mean;
    c.feature_cov[k] = cov / static_cast<double>(rows.size() - 1) + 1e-3 * Eigen::Matrix4d::Identity();
  }
  fit_post_model(leader, c);
  if (leader.size() < 3 * kMinSamplesPerAction) return c;
  // Residuals of the full prediction (posterior-weighted offsets), then the sigmas by maximum
  // likelihood, then the scale that gives the training coverage asked for.
  std::vector<Residual> rs;
  rs.reserve(leader.size());
  for (const auto* s : leader) {
    const auto p = direction_posterior(s->cluster, c);
    Residual x{&s->cluster, {}, {}};
    Eigen::Vector2d off;
    mixture_offset(s->cluster, c, p, off, x.spread);
    x.r = offset_of(s->cluster, s->truth) - off;
    rs.push_back(x);
  }
  fit_sigmas(rs, c);
  std::vector<double> d2;
  d2.reserve(rs.size());
  for (const auto& x : rs) {
    const Eigen::Matrix2d S = total_lat_depth(*x.m, c.disparity_sigma_px, c.lateral_sigma_px, c.model_sigma_m,
                                              c.truncated_sigma_m, 1.0, x.spread);
    d2.push_back(x.r.dot(S.ldlt().solve(x.r)));
  }
  c.scale = std::max(1e-3, scale_to_cover(std::move(d2), o.coverage));
  c.fitted = true;
  return c;
}

}  // namespace trifuse::geometry
