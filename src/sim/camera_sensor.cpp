#include "camera_render.hpp"

#include <algorithm>

namespace trifuse::sim {

// The sensor: exposure and vignetting, shot + read noise (seeded per frame), gamma through a
// lookup table, 8-bit BGR.
StereoImages StereoCameraModel::Impl::sensor(std::uint64_t noise_seed, const Frame& f) {
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const std::array<cv::Mat, 2>& img = f.img;
  cv::RNG cvrng(noise_seed);
  StereoImages out;
  const float inv_gamma = static_cast<float>(1.0 / opt.gamma);
  const float read2 = static_cast<float>(opt.read_noise_sigma * opt.read_noise_sigma);
  const float shot2 = static_cast<float>(opt.shot_noise_sigma_full_scale * opt.shot_noise_sigma_full_scale);
  // Gamma table on a fine grid: 4096 steps over [0, 1].
  std::vector<std::uint8_t> lut(4097);
  for (int i = 0; i <= 4096; ++i)
    lut[static_cast<std::size_t>(i)] = cv::saturate_cast<std::uint8_t>(255.0 * std::pow(i / 4096.0, inv_gamma));
  for (int k = 0; k < 2; ++k) {
    cv::Mat& noise = eyes[k].noise;
    noise.create(H, W, CV_32FC3);
    cvrng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat o8(H, W, CV_8UC3);
    const float* I = img[k].ptr<float>();
    const float* Z = noise.ptr<float>();
    std::uint8_t* O = o8.ptr<std::uint8_t>();
    const float ex = static_cast<float>(opt.exposure);
    for (std::size_t i = 0; i < N; ++i) {
      const float vg = vignette[i] * ex;
      for (int c = 0; c < 3; ++c) {
        const float s = std::max(0.f, I[3 * i + c] * vg);
        float y = s + Z[3 * i + c] * std::sqrt(read2 + shot2 * s);
        y = std::clamp(y, 0.f, 1.f);
        O[3 * i + (2 - c)] = lut[static_cast<std::size_t>(y * 4096.f + 0.5f)];  // RGB -> BGR
      }
    }
    (k == 0 ? out.left : out.right) = o8;
  }
  return out;
}

// What was rendered, for tests: depth and target mask per eye, the share of the target in view
// and its contrast in the output image.
void StereoCameraModel::Impl::fill_truth(const Scene& scene, const Frame& f, const StereoImages& out, bool recast,
                                         CameraTruth& truth) const {
  const PoolGeometry& pool = scene.pool();
  const std::array<cv::Mat, 2>& depth = f.depth;
  const std::array<cv::Mat, 2>& mask = f.mask;
  truth.target_recast = recast;
  const std::vector<Eigen::Vector3d> samples = scene.surface_samples(100);
  const int ring = std::max(4, W / 40);
  for (int k = 0; k < 2; ++k) {
    truth.depth_m[k] = depth[k].clone();
    truth.target_mask[k] = mask[k];
    const Eigen::Isometry3d T_opt_world = eyes[k].T_world_opt.inverse();
    int seen = 0, inside = 0;
    for (const auto& p : samples) {
      if (p.z() >= pool.water_depth_m) continue;
      const Eigen::Vector3d X = T_opt_world * p;
      if (X.z() <= 0.01) continue;
      ++seen;
      const Eigen::Vector2d uv = project(X);
      if (uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < W - 0.5 && uv.y() < H - 0.5) ++inside;
    }
    truth.fraction_in_view[k] = seen ? static_cast<double>(inside) / seen : 0.0;
    const cv::Mat& im = k == 0 ? out.left : out.right;
    truth.contrast[k] = target_contrast(im, mask[k], ring, &truth.background_contrast[k]);
  }
}

}  // namespace trifuse::sim
