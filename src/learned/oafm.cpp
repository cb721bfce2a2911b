#include "trifuse/learned/oafm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Points closer to the camera plane than this are "behind" it: their projection is unbounded.
constexpr double kMinDepthM = 1e-3;

/// Two unit vectors that complete `axis` to an orthonormal basis.
std::pair<Eigen::Vector3d, Eigen::Vector3d> orthonormal_basis(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d helper = std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = axis.cross(helper).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1).normalized();
  return {e1, e2};
}

/// Pinhole projection with Brown-Conrady distortion (OpenCV's model) of a point in the optical frame.
Eigen::Vector2d project(const PinholeIntrinsics& k, const Eigen::Vector3d& p_optical) {
  const double x = p_optical.x() / p_optical.z();
  const double y = p_optical.y() / p_optical.z();
  const auto& d = k.distortion;  // k1 k2 p1 p2 k3
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return {k.fx_px * xd + k.cx_px, k.fy_px * yd + k.cy_px};
}

}  // namespace

std::vector<Problem> OafmOptions::validate() const {
  Problems p;
  p.require(gamma_u > 0 && std::isfinite(gamma_u), "gamma_u", "must be > 0 (got " + format_number(gamma_u) + ")");
  p.require(gamma_v > 0 && std::isfinite(gamma_v), "gamma_v", "must be > 0 (got " + format_number(gamma_v) + ")");
  p.require(lower_m >= 0 && std::isfinite(lower_m), "lower_m", "must be >= 0 (got " + format_number(lower_m) + ")");
  p.require(upper_m > lower_m && std::isfinite(upper_m), "upper_m",
            "must be finite and > lower_m (got " + format_number(upper_m) + ")");
  p.require(rim_samples >= 8, "rim_samples", "must be >= 8 (got " + std::to_string(rim_samples) + ")");
  p.require(min_valid_fraction > 0 && min_valid_fraction <= 1, "min_valid_fraction",
            "must be in (0, 1] (got " + format_number(min_valid_fraction) + ")");
  return p.take();
}

std::optional<BeamBoundsPx> project_cross_section(const Ranger& ranger, double range_m,
                                                  const PinholeIntrinsics& intrinsics,
                                                  const Eigen::Isometry3d& T_head_optical, int rim_samples) {
  if (!std::isfinite(range_m) || range_m <= 0 || rim_samples < 3) return std::nullopt;
  const Eigen::Vector3d axis = ranger.axis_head();
  const auto [b1, b2] = orthonormal_basis(axis);
  const Eigen::Vector3d e1 = b1, e2 = b2;  // named copies: clang 14 cannot capture a structured binding
  const Eigen::Vector3d centre = ranger.position_head_m + range_m * axis;
  const double radius = range_m * std::tan(ranger.half_angle_deg * kPi / 180.0);
  const Eigen::Isometry3d T_optical_head = T_head_optical.inverse();
  const auto rim = [&](double t) -> Eigen::Vector3d {
    return T_optical_head * (centre + radius * (std::cos(t) * e1 + std::sin(t) * e2));
  };
  // Coarse pass over the rim: every point must lie in front of the camera.
  const double step = 2.0 * kPi / rim_samples;
  std::vector<Eigen::Vector2d> uv(static_cast<std::size_t>(rim_samples));
  for (int i = 0; i < rim_samples; ++i) {
    const Eigen::Vector3d p = rim(step * i);
    if (p.z() < kMinDepthM) return std::nullopt;
    uv[static_cast<std::size_t>(i)] = project(intrinsics, p);
  }
  // Each of the four extremes (min u, max u, min v, max v) is refined around its best sample by a
  // golden-section search, so the bounds do not depend on where the samples fall.
  const auto extreme = [&](int axis_index, double sign) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < uv.size(); ++i)
      if (sign * uv[i][axis_index] > sign * uv[best][axis_index]) best = i;
    const auto f = [&](double t) {
      const Eigen::Vector3d p = rim(t);
      return p.z() < kMinDepthM ? -std::numeric_limits<double>::infinity() : sign * project(intrinsics, p)[axis_index];
    };
    constexpr double kInvPhi = 0.6180339887498949;
    double a = step * static_cast<double>(best) - step, b = step * static_cast<double>(best) + step;
    double c = b - kInvPhi * (b - a), d = a + kInvPhi * (b - a);
    double fc = f(c), fd = f(d);
    for (int it = 0; it < 60; ++it) {
      if (fc > fd) {
        b = d, d = c, fd = fc;
        c = b - kInvPhi * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + kInvPhi * (b - a), fd = f(d);
      }
    }
    return sign * std::max({f(0.5 * (a + b)), sign * uv[best][axis_index]});
  };
  return BeamBoundsPx{extreme(0, -1.0), extreme(0, 1.0), extreme(1, -1.0), extreme(1, 1.0)};
}

ImageGaussian beam_gaussian(const BeamBoundsPx& b, double gamma_u, double gamma_v) {
  return {(b.u_upper + b.u_lower) / 2.0, (b.v_upper + b.v_lower) / 2.0, (b.u_upper - b.u_lower) / gamma_u,
          (b.v_upper - b.v_lower) / gamma_v};
}

std::optional<ImageGaussian> joint_gaussian(const std::vector<ImageGaussian>& beams) {
  if (beams.empty()) return std::nullopt;
  ImageGaussian j{0, 0, 0, 0};
  for (const auto& g : beams) {
    j.mu_u += g.mu_u;
    j.mu_v += g.mu_v;
    j.sigma_u += g.sigma_u * g.sigma_u;
    j.sigma_v += g.sigma_v * g.sigma_v;
  }
  const double n = static_cast<double>(beams.size());
  j.mu_u /= n;
  j.mu_v /= n;
  j.sigma_u = std::sqrt(j.sigma_u);
  j.sigma_v = std::sqrt(j.sigma_v);
  return j;
}

cv::Mat render_heatmap(const std::optional<ImageGaussian>& g, int width_px, int height_px) {
  cv::Mat out = cv::Mat::zeros(height_px, width_px, CV_32FC1);
  if (!g || !(g->sigma_u > 0) || !(g->sigma_v > 0)) return out;
  // The covariance is diagonal: the Gaussian is the outer product of two 1-D profiles.
  std::vector<float> gu(static_cast<std::size_t>(width_px));
  for (int u = 0; u < width_px; ++u) {
    const double d = (u - g->mu_u) / g->sigma_u;
    gu[static_cast<std::size_t>(u)] = static_cast<float>(std::exp(-0.5 * d * d));
  }
  for (int v = 0; v < height_px; ++v) {
    const double d = (v - g->mu_v) / g->sigma_v;
    const float gv = static_cast<float>(std::exp(-0.5 * d * d));
    auto* row = out.ptr<float>(v);
    for (int u = 0; u < width_px; ++u) row[u] = gv * gu[static_cast<std::size_t>(u)];
  }
  return out;
}

Oafm::Oafm(const SensorRig& rig, int width_px, int height_px, OafmOptions options)
    : rangers_(rig.rangers), options_(std::move(options)) {
  Problems p;
  p.nested("oafm", options_.validate());
  p.require(width_px > 0 && height_px > 0, "input.size_px",
            "must be > 0 (got " + std::to_string(width_px) + "x" + std::to_string(height_px) + ")");
  p.nested("rig.camera", rig.camera.validate());
  if (!p.list().empty()) {
    std::vector<std::string> lines;
    for (const auto& problem : p.list()) lines.push_back(problem.to_string());
    throw ConfigError(lines);
  }
  intrinsics_ = rig.camera.intrinsics.scaled_to(width_px, height_px);
  T_head_optical_ = options_.eye == Eye::kLeft ? rig.camera.T_head_left_optical() : rig.camera.T_head_right_optical();
}

std::vector<bool> Oafm::sees_target(const Eigen::VectorXd& range_m) const {
  std::vector<bool> sees(rangers_.size(), false);
  for (std::size_t j = 0; j < rangers_.size() && j < static_cast<std::size_t>(range_m.size()); ++j) {
    const double r = range_m[static_cast<Eigen::Index>(j)];
    sees[j] = std::isfinite(r) && r >= options_.lower_m && r <= options_.upper_m;
  }
  return sees;
}

std::optional<ImageGaussian> Oafm::joint(const Eigen::VectorXd& range_m) const {
  const auto sees = sees_target(range_m);
  std::vector<ImageGaussian> beams;
  for (std::size_t j = 0; j < rangers_.size(); ++j) {
    if (!sees[j]) continue;
    const auto bounds = project_cross_section(rangers_[j], range_m[static_cast<Eigen::Index>(j)], intrinsics_,
                                              T_head_optical_, options_.rim_samples);
    if (bounds) beams.push_back(beam_gaussian(*bounds, options_.gamma_u, options_.gamma_v));
  }
  return joint_gaussian(beams);
}

cv::Mat Oafm::heatmap(const Eigen::VectorXd& range_m) const {
  return render_heatmap(joint(range_m), intrinsics_.width_px, intrinsics_.height_px);
}

cv::Mat resize_to_rgb(const cv::Mat& bgr, int width_px, int height_px) {
  if (bgr.empty() || bgr.depth() != CV_8U || (bgr.channels() != 3 && bgr.channels() != 1))
    throw ModelError("OAFM: expected a non-empty 8-bit BGR or grey image");
  cv::Mat resized;
  const bool shrink = bgr.cols >= width_px && bgr.rows >= height_px;
  cv::resize(bgr, resized, cv::Size(width_px, height_px), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat rgb;
  cv::cvtColor(resized, rgb, bgr.channels() == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_GRAY2RGB);
  cv::Mat out;
  rgb.convertTo(out, CV_32FC3, 1.0 / 255.0);
  return out;
}

cv::Mat Oafm::rgba(const cv::Mat& bgr, const Eigen::VectorXd& range_m) const {
  const cv::Mat rgb = resize_to_rgb(bgr, intrinsics_.width_px, intrinsics_.height_px);
  std::vector<cv::Mat> channels;
  cv::split(rgb, channels);
  channels.push_back(heatmap(range_m));
  cv::Mat out;
  cv::merge(channels, out);
  return out;
}

}  // namespace trifuse::learned
