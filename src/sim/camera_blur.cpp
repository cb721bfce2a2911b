#include "camera_render.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace trifuse::sim {

namespace {

// A normalized line kernel along the image motion (bu, bv) [px] of length len.
cv::Mat line_kernel(double bu, double bv, double len) {
  const int ks = 2 * static_cast<int>(std::ceil(0.5 * len)) + 1;
  cv::Mat ker = cv::Mat::zeros(ks, ks, CV_32F);
  const int steps = 4 * ks;
  for (int s = 0; s <= steps; ++s) {
    const double a = static_cast<double>(s) / steps - 0.5;
    const int x = std::clamp(static_cast<int>(std::lround(ks / 2 + a * bu)), 0, ks - 1);
    const int y = std::clamp(static_cast<int>(std::lround(ks / 2 + a * bv)), 0, ks - 1);
    ker.at<float>(y, x) += 1.f;
  }
  ker /= cv::sum(ker)[0];
  return ker;
}

}  // namespace

// Forward scatter: a Gaussian blur whose sigma grows with each pixel's (effective) range,
// blended between a few fixed blur levels.
void StereoCameraModel::Impl::forward_scatter(Frame& f) const {
  if (water.forward_scatter_px_per_m <= 0) return;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  std::array<cv::Mat, 2>& img = f.img;
  std::array<cv::Mat, 2>& depth = f.depth;
  const double scale = water.forward_scatter_px_per_m * W / opt.forward_scatter_reference_width_px;
  static const double levels[] = {0.0, 0.75, 1.5, 3.0, 6.0, 12.0};
  for (int k = 0; k < 2; ++k) {
    std::vector<float> sig(N);
    float smax = 0;
    const float* D = depth[k].ptr<float>();
    for (std::size_t i = 0; i < N; ++i) {
      const float z = std::isfinite(D[i]) ? std::min(D[i], 20.f) : 20.f;
      sig[i] = static_cast<float>(scale * z * range_mult[i]);
      smax = std::max(smax, sig[i]);
    }
    std::vector<cv::Mat> blurred{img[k]};
    for (int l = 1; l < 6 && levels[l - 1] < smax; ++l) {
      cv::Mat b;
      cv::GaussianBlur(img[k], b, cv::Size(0, 0), levels[l]);
      blurred.push_back(b);
    }
    cv::Mat out(H, W, CV_32FC3);
    float* O = out.ptr<float>();
    const int nl = static_cast<int>(blurred.size());
    for (std::size_t i = 0; i < N; ++i) {
      int l = 0;
      while (l + 1 < nl && levels[l + 1] < sig[i]) ++l;
      const float* A = blurred[l].ptr<float>();
      if (l + 1 >= nl) {
        for (int c = 0; c < 3; ++c) O[3 * i + c] = A[3 * i + c];
        continue;
      }
      const float* B = blurred[l + 1].ptr<float>();
      const float w = static_cast<float>((sig[i] - levels[l]) / (levels[l + 1] - levels[l]));
      for (int c = 0; c < 3; ++c) O[3 * i + c] = (1 - w) * A[3 * i + c] + w * B[3 * i + c];
    }
    img[k] = out;
  }
}

// Camera-motion blur during the exposure (a moving head, e.g. river heave): a line kernel
// along the image motion of the head's velocity at the scene's median depth.
void StereoCameraModel::Impl::motion_blur(const Eigen::Isometry3d& T_world_head, double t_s, Frame& f) {
  std::array<cv::Mat, 2>& img = f.img;
  std::array<cv::Mat, 2>& depth = f.depth;
  Eigen::Vector3d head_velocity = Eigen::Vector3d::Zero();
  if (have_prev && t_s > prev_t) head_velocity = (T_world_head.translation() - prev_head_t) / (t_s - prev_t);
  have_prev = true;
  prev_t = t_s;
  prev_head_t = T_world_head.translation();
  if (head_velocity.norm() * opt.exposure_time_s > 1e-5) {
    for (int k = 0; k < 2; ++k) {
      std::vector<float> zs;
      for (int v = 0; v < H; v += 8)
        for (int u = 0; u < W; u += 8) {
          const float z = depth[k].at<float>(v, u);
          if (std::isfinite(z)) zs.push_back(z);
        }
      if (zs.empty()) continue;
      std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
      const double z_med = std::max(0.05f, zs[zs.size() / 2]);
      const Eigen::Vector3d vc = eyes[k].T_world_opt.linear().transpose() * head_velocity;
      const double bu = -K.fx_px * vc.x() * opt.exposure_time_s / z_med;
      const double bv = -K.fy_px * vc.y() * opt.exposure_time_s / z_med;
      const double len = std::hypot(bu, bv);
      if (len < 0.5) continue;
      cv::filter2D(img[k], img[k], -1, line_kernel(bu, bv, len), cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    }
  }
}

}  // namespace trifuse::sim
