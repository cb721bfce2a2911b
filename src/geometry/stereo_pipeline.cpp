#include "stereo_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "frame_posts.hpp"
#include "target_cluster.hpp"

namespace trifuse::geometry {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string size_text(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

std::string type_text(const cv::Mat& m) {
  static const char* depths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string("CV_") + depths[m.depth()] + "C" + std::to_string(m.channels());
}

// The working size for an input size: the input itself, or downscaled to the width limit.
cv::Size working_size(cv::Size input, int max_width) {
  if (max_width <= 0 || input.width <= max_width) return input;
  const double s = static_cast<double>(max_width) / input.width;
  return {max_width, std::max(1, static_cast<int>(std::lround(input.height * s)))};
}

// Bilinear interpolation of a coarse grid (node (i, j) at pixel (i * stride, j * stride)).
cv::Mat upsample_grid(const cv::Mat& coarse, int stride, cv::Size full) {
  cv::Mat out(full, CV_32F);
  for (int v = 0; v < full.height; ++v) {
    const double gy = static_cast<double>(v) / stride;
    const int j0 = std::min(static_cast<int>(gy), coarse.rows - 1);
    const int j1 = std::min(j0 + 1, coarse.rows - 1);
    const double fy = std::clamp(gy - j0, 0.0, 1.0);
    for (int u = 0; u < full.width; ++u) {
      const double gx = static_cast<double>(u) / stride;
      const int i0 = std::min(static_cast<int>(gx), coarse.cols - 1);
      const int i1 = std::min(i0 + 1, coarse.cols - 1);
      const double fx = std::clamp(gx - i0, 0.0, 1.0);
      const double top = (1 - fx) * coarse.at<float>(j0, i0) + fx * coarse.at<float>(j0, i1);
      const double bot = (1 - fx) * coarse.at<float>(j1, i0) + fx * coarse.at<float>(j1, i1);
      out.at<float>(v, u) = static_cast<float>((1 - fy) * top + fy * bot);
    }
  }
  return out;
}

}  // namespace

std::string check_stereo_images(const StereoImages& images, const PinholeIntrinsics& k) {
  const cv::Mat& l = images.left;
  const cv::Mat& r = images.right;
  if (l.empty() || r.empty()) return std::string("empty stereo image (") + (l.empty() ? "left" : "right") + ")";
  if (l.type() != CV_8UC3 || r.type() != CV_8UC3)
    return "stereo images must be 8-bit BGR (CV_8UC3), got left " + type_text(l) + ", right " + type_text(r);
  if (l.size() != r.size()) return "left and right images differ in size: " + size_text(l) + " vs " + size_text(r);
  // Same aspect ratio as the rig's intrinsics (within one pixel of rounding): scale them.
  const double expected_h = static_cast<double>(l.cols) * k.height_px / k.width_px;
  if (std::abs(expected_h - l.rows) > std::max(1.0, 0.5 * l.rows / k.height_px))
    return "image size " + size_text(l) + " does not have the aspect ratio of the rig's intrinsics (" +
           std::to_string(k.width_px) + "x" + std::to_string(k.height_px) + ")";
  if (l.cols < 32 || l.rows < 24) return "stereo images too small: " + size_text(l);
  return "";
}

StereoPipeline::StereoPipeline(const SensorRig& rig, const StereoTriangulationOptions& options)
    : rig_(rig),
      options_(options),
      environment_(std::make_shared<const EnvironmentMap>(EnvironmentMap::from_pool(options.foreground.environment))) {}

StereoPipeline::StereoPipeline(const StereoPipeline& other) = default;

std::shared_ptr<const StereoGeometry> StereoPipeline::geometry_for(cv::Size input) {
  const cv::Size w = working_size(input, options_.matching.max_working_width_px);
  const auto key = std::make_pair(w.width, w.height);
  auto it = geometries_.find(key);
  if (it != geometries_.end()) return it->second;
  auto g = build_geometry(w);
  geometries_[key] = g;
  return g;
}

std::shared_ptr<const StereoGeometry> StereoPipeline::build_geometry(cv::Size size) const {
  auto g = std::make_shared<StereoGeometry>();
  g->size = size;
  const PinholeIntrinsics k = rig_.camera.intrinsics.scaled_to(size.width, size.height);
  cv::Mat K, D;
  cv::eigen2cv(k.K(), K);
  cv::eigen2cv(Eigen::Matrix<double, 5, 1>(k.distortion), D);
  D = D.reshape(1, 1);
  // x_right = R x_left + T (OpenCV's stereoRectify convention).
  const Eigen::Isometry3d T_hl = rig_.camera.T_head_left_optical();
  const Eigen::Isometry3d T_right_left = rig_.camera.T_head_right_optical().inverse() * T_hl;
  cv::Mat R, T, R1, R2, P1, P2, Q;
  cv::eigen2cv(Eigen::Matrix3d(T_right_left.linear()), R);
  cv::eigen2cv(Eigen::Vector3d(T_right_left.translation()), T);
  cv::stereoRectify(K, D, K, D, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);
  g->focal_px = P1.at<double>(0, 0);
  g->cx_px = P1.at<double>(0, 2);
  g->cy_px = P1.at<double>(1, 2);
  g->baseline_m = std::abs(P2.at<double>(0, 3) / P2.at<double>(0, 0));
  const bool parallel = cv::norm(R1, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) < 1e-9 &&
                        cv::norm(R2, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) < 1e-9 && cv::norm(D) == 0.0 &&
                        std::abs(g->focal_px - k.fx_px) < 1e-9 && std::abs(k.fx_px - k.fy_px) < 1e-9 &&
                        std::abs(g->cx_px - k.cx_px) < 1e-9 && std::abs(g->cy_px - k.cy_px) < 1e-9;
  g->needs_remap = !parallel;
  if (g->needs_remap) {
    cv::initUndistortRectifyMap(K, D, R1, P1, size, CV_32FC1, g->map_left_x, g->map_left_y);
    cv::initUndistortRectifyMap(K, D, R2, P2, size, CV_32FC1, g->map_right_x, g->map_right_y);
  }
  Eigen::Matrix3d R1e;
  cv::cv2eigen(R1, R1e);
  Eigen::Isometry3d T_left_rect = Eigen::Isometry3d::Identity();
  T_left_rect.linear() = R1e.transpose();  // rectified -> left optical
  g->T_world_rect = rig_.T_world_head_iso() * T_hl * T_left_rect;
  const double max_disp = g->disparity_for_depth(options_.matching.min_depth_m);
  g->num_disparities = std::max(16, 16 * static_cast<int>(std::ceil(max_disp / 16.0)));

  // Background: the disparity of the first occupied voxel along every stride-th pixel's ray.
  const int s = std::max(1, options_.foreground.ray_stride_px);
  const int gw = (size.width - 1) / s + 2, gh = (size.height - 1) / s + 2;
  cv::Mat coarse(gh, gw, CV_32F);
  const Eigen::Vector3d origin = g->T_world_rect.translation();
  const double max_range = 2.0 * options_.matching.max_depth_m + 10.0;
  for (int j = 0; j < gh; ++j)
    for (int i = 0; i < gw; ++i) {
      const Eigen::Vector3d ray((i * s - g->cx_px) / g->focal_px, (j * s - g->cy_px) / g->focal_px, 1.0);
      const auto t = environment_->cast_ray(origin, g->T_world_rect.linear() * ray, max_range);
      coarse.at<float>(j, i) = t ? static_cast<float>(g->focal_px * g->baseline_m / (*t / ray.norm())) : 0.0f;
    }
  g->background_disparity_px = upsample_grid(coarse, s, size);
  return g;
}

cv::Mat StereoPipeline::disparity(const StereoGeometry& g, const cv::Mat& left, const cv::Mat& right) {
  const auto& m = options_.matching;
  const int nd = g.num_disparities;
  const int bs = m.block_size_px;
  auto sgbm = cv::StereoSGBM::create(0, nd, bs, 8 * bs * bs, 32 * bs * bs, m.disp12_max_diff_px, 0,
                                     m.uniqueness_ratio, m.speckle_window_px, m.speckle_range_px,
                                     m.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
  // Pad on the left so that the first num_disparities columns get a disparity too.
  cv::Mat lp, rp, disp16;
  cv::copyMakeBorder(left, lp, 0, 0, nd, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(right, rp, 0, 0, nd, 0, cv::BORDER_REPLICATE);
  sgbm->compute(lp, rp, disp16);
  cv::Mat disp;
  disp16(cv::Rect(nd, 0, left.cols, left.rows)).convertTo(disp, CV_32F, 1.0 / 16.0);
  if (m.min_texture > 0) {
    // Matching is blind where the left image has no horizontal structure (a far, hazy wall,
    // a uniform hull face): SGBM fills such pixels from its neighbours. Drop them.
    cv::Mat gx, texture;
    cv::Sobel(left, gx, CV_16S, 1, 0, 3, 0.25);
    gx = cv::abs(gx);
    gx.convertTo(texture, CV_32F);
    cv::blur(texture, texture, cv::Size(bs, bs));
    disp.setTo(-1.0f, texture < m.min_texture);
  }
  return disp;
}

PipelineResult StereoPipeline::run(const StereoImages& images, bool keep_images) {
  PipelineResult result;
  auto t0 = std::chrono::steady_clock::now();
  const auto g = geometry_for(images.left.size());
  cv::Mat lg, rg;
  cv::cvtColor(images.left, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(images.right, rg, cv::COLOR_BGR2GRAY);
  if (lg.size() != g->size) {
    cv::resize(lg, lg, g->size, 0, 0, cv::INTER_AREA);
    cv::resize(rg, rg, g->size, 0, 0, cv::INTER_AREA);
  }
  if (g->needs_remap) {
    cv::remap(lg, lg, g->map_left_x, g->map_left_y, cv::INTER_LINEAR);
    cv::remap(rg, rg, g->map_right_x, g->map_right_y, cv::INTER_LINEAR);
  }
  result.stages_ms.emplace_back("rectify", ms_since(t0));
  t0 = std::chrono::steady_clock::now();
  const cv::Mat disp = disparity(*g, lg, rg);
  result.stages_ms.emplace_back("sgbm", ms_since(t0));

  // Foreground pixels, reprojected to the world and cropped to where the leader can be.
  t0 = std::chrono::steady_clock::now();
  const auto& fo = options_.foreground;
  const auto& pool = fo.environment.pool;
  const double z_target = rig_.T_world_head.translation_m.z() + fo.target_z_offset_m;
  const double d_min = g->disparity_for_depth(options_.matching.max_depth_m);
  const double fb = g->focal_px * g->baseline_m;
  const Eigen::Matrix3f R = g->T_world_rect.linear().cast<float>();
  const Eigen::Vector3f o = g->T_world_rect.translation().cast<float>();
  const float m = static_cast<float>(fo.water_margin_m);
  if (keep_images) {
    result.disparity_px = disp;
    result.foreground_mask = cv::Mat::zeros(disp.size(), CV_8U);
  }
  struct BandPoint {
    Eigen::Vector4f p;  // world x, y, z [m] and the left image's grey level
    int u;
    float d;
  };
  std::vector<BandPoint> band;
  std::vector<Eigen::Vector3f> high;  // foreground above the hull: the mount's posts
  // Foreground above the hull is the frame's posts: mark their (column, disparity) cells.
  const int nd = g->num_disparities;
  const int du = static_cast<int>(std::floor(fo.post_du_px));
  std::vector<unsigned char> post(static_cast<std::size_t>(disp.cols) * (nd + 2), 0);
  auto post_cell = [&](int u, float d) -> unsigned char& {
    return post[static_cast<std::size_t>(u) * (nd + 2) + std::clamp(static_cast<int>(d), 0, nd + 1)];
  };
  for (int v = 0; v < disp.rows; ++v) {
    const float* dr = disp.ptr<float>(v);
    const float* br = g->background_disparity_px.ptr<float>(v);
    for (int u = 0; u < disp.cols; ++u) {
      const float d = dr[u];
      if (!(d > d_min) || d <= br[u] * (1.0 + fo.margin_fraction) + fo.margin_px) continue;
      ++result.foreground_pixels;
      if (keep_images) result.foreground_mask.at<unsigned char>(v, u) = 255;
      const float z = static_cast<float>(fb / d);
      const Eigen::Vector3f pc((u - g->cx_px) * z / g->focal_px, (v - g->cy_px) * z / g->focal_px, z);
      const Eigen::Vector3f p = R * pc + o;
      if (p.x() < m || p.x() > pool.size_x_m - m || p.y() < m || p.y() > pool.size_y_m - m || p.z() < m ||
          p.z() > pool.water_depth_m - m)
        continue;
      const double dz = p.z() - z_target;
      if (dz > fo.post_above_m) {
        high.push_back(p);
        for (int k = std::max(0, u - du); k <= std::min(disp.cols - 1, u + du); ++k) post_cell(k, d) = 1;
      } else if (dz >= -fo.band_below_m && dz <= fo.band_above_m) {
        band.push_back({Eigen::Vector4f(p.x(), p.y(), p.z(), lg.at<unsigned char>(v, u)), u, d});
      }
    }
  }
  // A band point in a post's (column, disparity) cells is the foot of a post.
  auto beneath_post = [&](int u, float d) {
    bool is_post = false;
    for (float dd = -static_cast<float>(fo.post_dd_px); dd <= fo.post_dd_px + 1e-6f && !is_post; dd += 0.5f)
      is_post = post_cell(u, d + dd) != 0;
    return is_post;
  };
  std::vector<Eigen::Vector4f> points;
  points.reserve(band.size());
  for (const auto& b : band)
    if (!fo.suppress_posts || !beneath_post(b.u, b.d)) points.push_back(b.p);
  result.stages_ms.emplace_back("foreground", ms_since(t0));
  t0 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d T_rect_world = g->T_world_rect.inverse();
  const UnderPost under_post = [&](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d pc = T_rect_world * p_world;
    if (!(pc.z() > 0)) return false;
    const int u = static_cast<int>(std::lround(g->cx_px + g->focal_px * pc.x() / pc.z()));
    return u >= 0 && u < disp.cols && beneath_post(u, static_cast<float>(fb / pc.z()));
  };
  ClusterSearch search = find_target_cluster(points, *g, options_.cluster, under_post);
  result.stages_ms.emplace_back("cluster", ms_since(t0));
  result.clusters = search.clusters;
  if (keep_images) result.candidates = search.candidates;
  if (search.cluster) {
    result.cluster = std::move(search.cluster);
    const auto& c = *result.cluster;
    result.cluster->posts = find_post_pair(high, c.centroid_world_m.head<2>(), c.lateral_world, c.depth_world,
                                           options_.cluster.posts);
  } else {
    result.reason = search.reason + " (" + std::to_string(result.foreground_pixels) + " foreground pixels, " +
                    std::to_string(points.size()) + " in the band about the leader's depth)";
  }
  return result;
}

}  // namespace trifuse::geometry
