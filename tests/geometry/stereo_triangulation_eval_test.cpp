// Development evaluation of stereo_triangulation on a simulated dataset (disabled: it reads a
// dataset from disk and takes about a minute). Until `trifuse bench` lands this measures the
// issue's numbers the harness's way: fit on frames [0, fit_frames) of every case, test on the
// rest; in_view from the rig and a target envelope (BENCHMARK.md).
//
//   TRIFUSE_STEREO_DATA=/work/data/quick build/tests/trifuse_geometry_tests \
//     --gtest_also_run_disabled_tests --gtest_filter='StereoEval.*'
//
// Optional: TRIFUSE_STEREO_OPTIONS (a YAML file of estimator options), TRIFUSE_STEREO_DUMP (a
// CSV file of every test prediction), TRIFUSE_STEREO_FIT_FRAMES (default 30).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "trifuse/core/config.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"
#include "geometry/stereo_pipeline.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace trifuse::geometry {
namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

// Fraction of a 7 x 5 x 3 box (0..0.31 m forward of the reference point, +-0.075 m across,
// +-0.055 m vertically about the leader's depth) that projects inside the left image.
double in_view_fraction(const SensorRig& rig, const GroundTruth& t, double target_z) {
  const auto& k = rig.camera.intrinsics;
  const Eigen::Isometry3d T_cam_world = (rig.T_world_head_iso() * rig.camera.T_head_left_optical()).inverse();
  const Eigen::Vector3d f(-std::sin(t.heading_rad), std::cos(t.heading_rad), 0.0);
  const Eigen::Vector3d l(std::cos(t.heading_rad), std::sin(t.heading_rad), 0.0);
  int in = 0, n = 0;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int m = 0; m < 3; ++m) {
        const Eigen::Vector3d p = Eigen::Vector3d(t.x_m, t.y_m, target_z) + (0.31 * i / 6.0) * f +
                                  (-0.075 + 0.15 * j / 4.0) * l + Eigen::Vector3d(0, 0, -0.055 + 0.055 * m);
        const Eigen::Vector3d c = T_cam_world * p;
        ++n;
        if (c.z() <= 0) continue;
        const double u = k.fx_px * c.x() / c.z() + k.cx_px, v = k.fy_px * c.y() / c.z() + k.cy_px;
        if (u >= -0.5 && u < k.width_px - 0.5 && v >= -0.5 && v < k.height_px - 0.5) ++in;
      }
  return static_cast<double>(in) / n;
}

struct Tally {
  int n_in = 0, valid_in = 0, n_out = 0, invalid_out = 0, n_mid = 0, valid_mid = 0;
  double se = 0, se_x = 0, se_y = 0;
  int n_err = 0, covered = 0, dir_ok = 0;
  void add_error(const Estimate& e, const GroundTruth& t) {
    const Eigen::Vector2d r = e.position_world_m - Eigen::Vector2d(t.x_m, t.y_m);
    se += r.squaredNorm();
    se_x += r.x() * r.x();
    se_y += r.y() * r.y();
    ++n_err;
    covered += r.dot(e.covariance_m2.inverse() * r) <= 5.991;
    dir_ok += e.direction() == t.direction;
  }
  void print(const std::string& label) const {
    auto frac = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : std::nan(""); };
    std::printf("%-8s in_view>=0.5: valid %5.3f (n=%4d) | in_view=0: invalid %5.3f (n=%4d) | partial: valid %5.3f (n=%4d)"
                " | valid n=%4d rmse %6.4f m (x %6.4f y %6.4f) cov95 %5.3f dir_acc %5.3f\n",
                label.c_str(), frac(valid_in, n_in), n_in, frac(invalid_out, n_out), n_out, frac(valid_mid, n_mid),
                n_mid, n_err, std::sqrt(se / std::max(1, n_err)), std::sqrt(se_x / std::max(1, n_err)),
                std::sqrt(se_y / std::max(1, n_err)), frac(covered, n_err), frac(dir_ok, n_err));
  }
};

TEST(StereoEval, DISABLED_FitAndTestOnDataset) {
  const std::string dir = env_or("TRIFUSE_STEREO_DATA", "/work/data/quick");
  const int fit_frames = std::stoi(env_or("TRIFUSE_STEREO_FIT_FRAMES", "30"));
  const int test_stride = std::stoi(env_or("TRIFUSE_STEREO_TEST_STRIDE", "1"));
  data::DatasetReader reader(dir);
  const SensorRig rig = reader.header().rig;
  StereoTriangulationOptions options;
  const std::string opt_file = env_or("TRIFUSE_STEREO_OPTIONS", "");
  if (!opt_file.empty()) options = config::load<StereoTriangulationOptions>(config::load_file(opt_file), opt_file);
  StereoTriangulation est("stereo", options, rig);

  data::ObservationOptions oo;
  oo.acoustic = false;
  oo.pressure = false;
  std::vector<std::vector<std::size_t>> fit_idx, test_idx;
  for (const auto& id : reader.case_ids()) {
    const auto n = reader.open_case(id).frame_count();
    fit_idx.emplace_back();
    test_idx.emplace_back();
    for (std::size_t f = 0; f < n; ++f) if (static_cast<int>(f) < fit_frames)
        fit_idx.back().push_back(f);
      else if ((static_cast<int>(f) - fit_frames) % test_stride == 0)
        test_idx.back().push_back(f);
  }
  est.fit(data::DatasetSource(reader, reader.case_ids(), fit_idx, oo));
  const auto& c = est.calibration();
  std::printf("calibration: fitted %d sigma_d %.3f px sigma_px %.3f px sigma_m %.4f m sigma_t %.4f m scale %.3f\n",
              c.fitted, c.disparity_sigma_px, c.lateral_sigma_px, c.model_sigma_m, c.truncated_sigma_m, c.scale);
  for (int k = 0; k < 3; ++k)
    std::printf("  action %d offset a (%.4f, %.4f) b (%.4f, %.4f) feature mean (%.3f, %.3f, %.3f, %.3f) sd (%.3f, %.3f, %.3f, %.3f)\n", k,
                c.offset_a_m[k].x(), c.offset_a_m[k].y(), c.offset_b[k].x(), c.offset_b[k].y(), c.feature_mean[k][0],
                c.feature_mean[k][1], c.feature_mean[k][2], c.feature_mean[k][3], std::sqrt(c.feature_cov[k](0, 0)),
                std::sqrt(c.feature_cov[k](1, 1)), std::sqrt(c.feature_cov[k](2, 2)), std::sqrt(c.feature_cov[k](3, 3)));

  std::ofstream dump;
  const std::string dump_path = env_or("TRIFUSE_STEREO_DUMP", "");
  if (!dump_path.empty()) {
    dump.open(dump_path);
    dump << "case,frame,truth_x,truth_y,dir,in_view,valid,x,y,cov_xx,cov_xy,cov_yy,p_l,p_s,p_r,ms,reason\n";
  }
  std::map<std::string, Tally> rows;
  Tally all, near_all;
  std::vector<double> ms;
  const double target_z = rig.T_world_head.translation_m.z();
  data::DatasetSource test(reader, reader.case_ids(), test_idx, oo);
  test.for_each([&](const Observation& obs, const GroundTruth& t) {
    const Estimate e = est.estimate(obs);
    ms.push_back(e.timings.total_ms);
    const double iv = in_view_fraction(rig, t, target_z);
    char row[16];
    std::snprintf(row, sizeof row, "y%03d", static_cast<int>(std::lround(t.y_m * 100)));
    for (Tally* tl : {&rows[row], &all}) {
      if (iv >= 0.5 && t.y_m <= 1.9 + 1e-9) {
        ++tl->n_in;
        tl->valid_in += e.valid;
      } else if (iv == 0.0) {
        ++tl->n_out;
        tl->invalid_out += !e.valid;
      } else {
        ++tl->n_mid;
        tl->valid_mid += e.valid;
      }
      if (e.valid) tl->add_error(e, t);
    }
    if (dump.is_open())
      dump << obs.source << "," << obs.t_s << "," << t.x_m << "," << t.y_m << "," << to_code(t.direction) << "," << iv
           << "," << e.valid << "," << e.position_world_m.x() << "," << e.position_world_m.y() << ","
           << e.covariance_m2(0, 0) << "," << e.covariance_m2(0, 1) << "," << e.covariance_m2(1, 1) << ","
           << e.direction_prob[0] << "," << e.direction_prob[1] << "," << e.direction_prob[2] << ","
           << e.timings.total_ms << ",\"" << e.invalid_reason << "\"\n";
  });
  for (const auto& [label, t] : rows) t.print(label);
  all.print("all");
  std::sort(ms.begin(), ms.end());
  std::printf("latency median %.2f ms p95 %.2f ms over %zu frames\n", ms[ms.size() / 2], ms[ms.size() * 95 / 100],
              ms.size());
}

// Writes the disparity, background and foreground of one frame as PNGs (TRIFUSE_STEREO_CASE,
// TRIFUSE_STEREO_FRAME, into TRIFUSE_STEREO_DEBUG_DIR) and prints the chosen cluster.
TEST(StereoEval, DISABLED_DebugFrame) {
  const std::string dir = env_or("TRIFUSE_STEREO_DATA", "/work/data/quick");
  data::DatasetReader reader(dir);
  const SensorRig rig = reader.header().rig;
  const auto cr = reader.open_case(env_or("TRIFUSE_STEREO_CASE", "x100_y090_S"));
  const auto frame = static_cast<std::size_t>(std::stoi(env_or("TRIFUSE_STEREO_FRAME", "30")));
  const std::string out = env_or("TRIFUSE_STEREO_DEBUG_DIR", "/tmp");
  StereoTriangulationOptions options;
  const std::string opt_file = env_or("TRIFUSE_STEREO_OPTIONS", "");
  if (!opt_file.empty()) options = config::load<StereoTriangulationOptions>(config::load_file(opt_file), opt_file);
  StereoPipeline pipeline(rig, options);
  const StereoImages im = cr.load_images(frame);
  const auto r = pipeline.run(im, true);
  const auto g = pipeline.geometry_for(im.left.size());
  cv::Mat d8, b8;
  r.disparity_px.convertTo(d8, CV_8U, 255.0 / g->num_disparities);
  g->background_disparity_px.convertTo(b8, CV_8U, 255.0 / g->num_disparities);
  cv::imwrite(out + "/dbg_left.png", im.left);
  cv::imwrite(out + "/dbg_disp.png", d8);
  cv::imwrite(out + "/dbg_bg.png", b8);
  cv::imwrite(out + "/dbg_fg.png", r.foreground_mask);
  cv::Mat dc, bc, fc, top, bottom, all;
  cv::applyColorMap(d8, dc, cv::COLORMAP_JET);
  cv::applyColorMap(b8, bc, cv::COLORMAP_JET);
  cv::cvtColor(r.foreground_mask, fc, cv::COLOR_GRAY2BGR);
  cv::hconcat(im.left, dc, top);
  cv::hconcat(bc, fc, bottom);
  cv::vconcat(top, bottom, all);
  cv::imwrite(out + "/dbg_all.png", all);
  const auto t = cr.truth_at(cr.frame_time_s(frame));
  std::printf("truth %.3f %.3f %s; fg %d clusters %d %s\n", t.x_m, t.y_m, to_code(t.direction), r.foreground_pixels,
              r.clusters, r.reason.c_str());
  for (const auto& [k, v] : r.stages_ms) std::printf("  %s %.2f ms\n", k.c_str(), v);
  std::vector<ClusterMeasurement> all_c = r.candidates;
  if (r.cluster) all_c.push_back(*r.cluster);
  for (const auto& m : all_c) {
    std::printf("centroid %.3f %.3f %.3f depth %.3f lat [%.3f %.3f] h %.3f n %d touch %d %d cov %.5f %.5f %.5f\n",
                m.centroid_world_m.x(), m.centroid_world_m.y(), m.centroid_world_m.z(), m.depth_m, m.lateral_min_m,
                m.lateral_max_m, m.height_m, m.points, m.touches_left, m.touches_right, m.cov_lat_depth_m2(0, 0),
                m.cov_lat_depth_m2(0, 1), m.cov_lat_depth_m2(1, 1));
  }
}

}  // namespace
}  // namespace trifuse::geometry
