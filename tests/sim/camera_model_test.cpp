// Tests of the stereo camera model: the paper's three visibility regimes, field of view,
// determinism, stereo geometry, options validation.
#include "trifuse/sim/camera_model.hpp"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "trifuse/core/error.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/propulsion.hpp"

namespace trifuse::sim {
namespace {

struct Shot {
  StereoImages images;
  CameraTruth truth;
};

Shot shoot(double x, double y, const Water& water, std::uint64_t seed = 7, int w = 320, int h = 240, double t = 30.0,
           CameraSimOptions opt = CameraSimOptions{}) {
  const SensorRig rig = SensorRig::paper_default();
  opt.width_px = w;
  opt.height_px = h;
  TargetPose pose;
  pose.x_m = x;
  pose.y_m = y;
  const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
  StereoCameraModel model(opt, water, rig.camera, seed);
  Rng rng = Rng::stream(seed, 0, Stream::kCamera);
  Shot s;
  s.images = model.render(scene, rig.T_world_head_iso(), t, Propulsion{}.thrusters(Direction::kStraight), rng, &s.truth);
  return s;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(CameraModel, ContrastFallsWithDistanceAndIsLowerInTheRiver) {
  const double ys[3] = {0.9, 1.9, 2.9};
  double pool[3], river[3], pool_bg[3];
  for (int i = 0; i < 3; ++i) {
    const Shot p = shoot(1.0, ys[i], Water::pool());
    const Shot r = shoot(1.0, ys[i], Water::river());
    pool[i] = p.truth.contrast[0];
    pool_bg[i] = p.truth.background_contrast[0];
    river[i] = r.truth.contrast[0];
    std::printf("y=%.1f pool contrast %.4f (background ring %.4f, target px %d)  river contrast %.4f\n", ys[i], pool[i],
                pool_bg[i], cv::countNonZero(p.truth.target_mask[0]), river[i]);
  }
  EXPECT_GT(pool[0], pool[1]);
  EXPECT_GT(pool[1], pool[2]);
  for (int i = 0; i < 3; ++i) EXPECT_LT(river[i], pool[i]) << "y = " << ys[i];
  // 2.9 m: "barely visible": well below the near contrast, yet clearly above the background's own
  // variation (texture + sensor noise) around it.
  EXPECT_LT(pool[2], 0.35 * pool[0]);
  EXPECT_LT(pool[2], 0.20);
  EXPECT_GT(pool[2], 1.5 * pool_bg[2]);
  EXPECT_GT(pool[0], 0.2);  // "crystal clear" at 0.9 m
}

TEST(CameraModel, FieldOfViewCutsTheTargetAtCloseRange) {
  const double f09c = shoot(1.0, 0.9, Water::pool()).truth.fraction_in_view[0];
  const double f09l = shoot(0.6, 0.9, Water::pool()).truth.fraction_in_view[0];
  const double f09r = shoot(1.4, 0.9, Water::pool()).truth.fraction_in_view[0];
  const double f19 = shoot(1.0, 1.9, Water::pool()).truth.fraction_in_view[0];
  const double f19l = shoot(0.6, 1.9, Water::pool()).truth.fraction_in_view[0];
  const double f29 = shoot(1.0, 2.9, Water::pool()).truth.fraction_in_view[0];
  const double f29l = shoot(0.6, 2.9, Water::pool()).truth.fraction_in_view[0];
  std::printf("fraction in view: y=0.9 x=1.0 %.3f x=0.6 %.3f x=1.4 %.3f | y=1.9 x=1.0 %.3f x=0.6 %.3f | y=2.9 x=1.0 %.3f x=0.6 %.3f\n",
              f09c, f09l, f09r, f19, f19l, f29, f29l);
  EXPECT_LT(f09l, 0.9);
  EXPECT_LT(f09r, 0.9);
  EXPECT_GT(f09l, 0.05);  // partly, not entirely, out of view
  EXPECT_GE(f19, 0.5);
  EXPECT_GE(f19l, 0.5);
  EXPECT_GT(f29, 0.98);
  EXPECT_GT(f29l, 0.98);
}

TEST(CameraModel, SameSeedSameBytesOtherSeedOtherImages) {
  const Shot a = shoot(1.0, 1.9, Water::pool(), 11);
  const Shot b = shoot(1.0, 1.9, Water::pool(), 11);
  const Shot c = shoot(1.0, 1.9, Water::pool(), 12);
  EXPECT_TRUE(same_bytes(a.images.left, b.images.left));
  EXPECT_TRUE(same_bytes(a.images.right, b.images.right));
  EXPECT_FALSE(same_bytes(a.images.left, c.images.left));
  EXPECT_GT(cv::norm(a.images.left, c.images.left, cv::NORM_L1) / a.images.left.total(), 1.0);
  ASSERT_EQ(a.images.left.type(), CV_8UC3);
  EXPECT_EQ(a.images.left.cols, 320);
  EXPECT_EQ(a.images.left.rows, 240);
}

// The target's horizontal shift between the eyes, found by normalised cross-correlation of the
// left image's target patch along the right image's rows, against B fx / Z from the depth buffer.
TEST(CameraModel, StereoDisparityMatchesBaselineTimesFocalOverDepth) {
  const SensorRig rig = SensorRig::paper_default();
  const double B = rig.camera.baseline_m();
  for (double y : {1.2, 1.9}) {
    const Shot s = shoot(1.0, y, Water::pool(), 3, 640, 480);
    const PinholeIntrinsics K = rig.camera.intrinsics.scaled_to(640, 480);
    const cv::Mat& mask = s.truth.target_mask[0];
    ASSERT_GT(cv::countNonZero(mask), 200);
    // The target's near face (propeller plane and hull cap): mask pixels within 4 cm of the
    // nearest depth. Expected disparity: median over them of B fx / Z, Z the optical-axis depth.
    double r_min = 1e9;
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u)
        if (mask.at<std::uint8_t>(v, u)) r_min = std::min(r_min, static_cast<double>(s.truth.depth_m[0].at<float>(v, u)));
    cv::Mat near = cv::Mat::zeros(mask.size(), CV_8U);
    std::vector<double> disp;
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u) {
        if (!mask.at<std::uint8_t>(v, u)) continue;
        const double r = s.truth.depth_m[0].at<float>(v, u);
        if (r > r_min + 0.04) continue;
        near.at<std::uint8_t>(v, u) = 255;
        const double xn = (u - K.cx_px) / K.fx_px, yn = (v - K.cy_px) / K.fy_px;
        const double Z = r / std::sqrt(1 + xn * xn + yn * yn);
        disp.push_back(B * K.fx_px / Z);
      }
    ASSERT_GT(disp.size(), 100u);
    const cv::Rect box = cv::boundingRect(near);
    std::nth_element(disp.begin(), disp.begin() + disp.size() / 2, disp.end());
    const double expected = disp[disp.size() / 2];
    cv::Mat gl, gr;
    cv::cvtColor(s.images.left, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(s.images.right, gr, cv::COLOR_BGR2GRAY);
    const cv::Mat tmpl = gl(box);
    cv::Mat tmask;
    near(box).convertTo(tmask, CV_8U);
    // Search the right image in a band of +-4 rows, shifts 0..60 px to the left; the sum of
    // squared differences over the near-face pixels only (the background has other disparities).
    const int max_d = 60, band = 4;
    const cv::Rect search(std::max(0, box.x - max_d), std::max(0, box.y - band),
                          std::min(box.x + box.width, gr.cols) - std::max(0, box.x - max_d),
                          std::min(box.height + 2 * band, gr.rows - std::max(0, box.y - band)));
    cv::Mat score;
    cv::matchTemplate(gr(search), tmpl, score, cv::TM_SQDIFF, tmask);
    cv::Point best;
    double best_ssd;
    cv::minMaxLoc(score, &best_ssd, nullptr, &best, nullptr);
    const double rms_diff = std::sqrt(best_ssd / cv::countNonZero(tmask));
    const double measured = box.x - (search.x + best.x);
    const double dy = (search.y + best.y) - box.y;
    std::printf("y=%.1f: disparity measured %.1f px, expected B fx / Z = %.2f px (rms grey difference %.1f, dy %.0f)\n", y,
                measured, expected, rms_diff, dy);
    EXPECT_NEAR(measured, expected, 2.0);
    EXPECT_NEAR(dy, 0.0, 1.0);  // rectified pair: no vertical disparity
    EXPECT_LT(rms_diff, 15.0);
    // The match is distinct: 6 px off it the difference is clearly larger.
    for (int off : {-6, 6}) {
      const int x = best.x + off;
      if (x < 0 || x >= score.cols) continue;
      EXPECT_GT(score.at<float>(best.y, x), 1.5 * best_ssd) << "offset " << off;
    }
  }
}

TEST(CameraModel, ValidateListsEveryBadField) {
  CameraSimOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.width_px = 0;
  o.exposure = -1;
  o.ambient_fraction = 1.5;
  o.tile_rgb = Eigen::Vector3d(0.5, 2.0, 0.5);
  o.caustic_waves = 0;
  o.propeller_blades = 0;
  o.read_noise_sigma = -0.1;
  o.gamma = 0.1;
  const auto problems = o.validate();
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key);
  for (const char* k : {"width_px", "exposure", "ambient_fraction", "tile_rgb", "caustic_waves", "propeller_blades",
                        "read_noise_sigma", "gamma"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_EQ(problems.size(), 8u);
  // The model refuses bad options with all problems in one ConfigError.
  try {
    StereoCameraModel m(o, Water::pool(), SensorRig::paper_default().camera, 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 8u);
  }
}

TEST(CameraModel, CausticsMoveAndPropellersBlur) {
  // The same case at two instants: the floor (no target, no particles there) changes.
  CameraSimOptions quiet;
  quiet.read_noise_sigma = 0;
  quiet.shot_noise_sigma_full_scale = 0;
  quiet.jet_particles_full_thrust = 0;
  Water w = Water::pool();
  w.particle_density_per_m3 = 0;
  const Shot a = shoot(1.0, 2.9, w, 5, 320, 240, 30.0, quiet);
  const Shot b = shoot(1.0, 2.9, w, 5, 320, 240, 30.3, quiet);
  const cv::Rect floor_rows(0, 200, 320, 40);
  const double change = cv::norm(a.images.left(floor_rows), b.images.left(floor_rows), cv::NORM_L1) /
                        (floor_rows.area() * 3.0);
  std::printf("mean floor change between t=30.0 and 30.3 s: %.2f grey levels\n", change);
  EXPECT_GT(change, 1.0);
  // Spinning propellers: one revolution per exposure smears the blades into a uniform disc; a
  // propeller at rest shows sharp blades (high spread of grey levels over the disc).
  const SensorRig rig = SensorRig::paper_default();
  TargetPose pose;
  pose.y_m = 1.2;
  const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
  quiet.width_px = 1280;
  quiet.height_px = 960;
  const auto disc_spread = [&](double spin_hz) {
    StereoCameraModel model(quiet, w, rig.camera, 5);
    Rng rng(5);
    std::array<ThrusterState, 2> thr{{{2.9, spin_hz}, {2.9, -spin_hz}}};
    const StereoImages im = model.render(scene, rig.T_world_head_iso(), 30.0, thr, rng);
    const Eigen::Isometry3d T = (rig.T_world_head_iso() * rig.camera.T_head_left_optical()).inverse();
    const Eigen::Vector3d X = T * scene.propeller_center(0);
    const PinholeIntrinsics K = model.intrinsics();
    const cv::Point c(static_cast<int>(K.fx_px * X.x() / X.z() + K.cx_px), static_cast<int>(K.fy_px * X.y() / X.z() + K.cy_px));
    // The blades show against the pool only outside the motor housing (radius 19 of 22.5 mm).
    const double r_px = 0.5 * scene.target().propeller_diameter_m * K.fx_px / X.z();
    cv::Mat ring = cv::Mat::zeros(im.left.size(), CV_8U);
    cv::circle(ring, c, static_cast<int>(0.97 * r_px), cv::Scalar(255), -1);
    cv::circle(ring, c, static_cast<int>(std::ceil(scene.target().thruster_radius_m * K.fx_px / X.z())) + 1, cv::Scalar(0), -1);
    cv::Mat grey;
    cv::cvtColor(im.left, grey, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, sd;
    cv::meanStdDev(grey, mean, sd, ring);
    return sd[0];
  };
  const double still = disc_spread(0.0), spinning = disc_spread(60.0);
  std::printf("propeller disc grey sd: at rest %.2f, spinning 60 Hz %.2f\n", still, spinning);
  EXPECT_GT(still, 1.5 * spinning);  // what remains when spinning is the pool behind the blades
  EXPECT_GT(still, 5.0);
}

// A small head motion (river heave) shifts the cached target layer instead of re-casting it; the
// shifted target must land where a fresh ray cast from the moved head puts it.
TEST(CameraModel, SmallHeadMotionShiftMatchesAFreshRayCast) {
  const SensorRig rig = SensorRig::paper_default();
  CameraSimOptions opt;
  opt.width_px = 640;
  opt.height_px = 480;
  TargetPose pose;
  pose.y_m = 1.9;
  const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
  const auto thr = Propulsion{}.thrusters(Direction::kStraight);
  Eigen::Isometry3d moved = rig.T_world_head_iso();
  moved.translation() += Eigen::Vector3d(0.004, 0.0, 0.01);
  const auto centroid = [](const cv::Mat& m) {
    const cv::Moments mo = cv::moments(m, true);
    return cv::Point2d(mo.m10 / mo.m00, mo.m01 / mo.m00);
  };
  StereoCameraModel cached(opt, Water::pool(), rig.camera, 1);
  Rng rng(1);
  CameraTruth t0, t1, fresh;
  cached.render(scene, rig.T_world_head_iso(), 30.0, thr, rng, &t0);
  cached.render(scene, moved, 30.25, thr, rng, &t1);
  EXPECT_TRUE(t0.target_recast);
  EXPECT_FALSE(t1.target_recast);
  StereoCameraModel other(opt, Water::pool(), rig.camera, 1);
  Rng rng2(1);
  other.render(scene, moved, 30.25, thr, rng2, &fresh);
  EXPECT_TRUE(fresh.target_recast);
  const cv::Point2d c0 = centroid(t0.target_mask[0]), c1 = centroid(t1.target_mask[0]), cf = centroid(fresh.target_mask[0]);
  std::printf("target centroid: before (%.2f, %.2f), shifted (%.2f, %.2f), fresh cast (%.2f, %.2f)\n", c0.x, c0.y, c1.x,
              c1.y, cf.x, cf.y);
  EXPECT_GT(c1.y - c0.y, 2.0);  // the head rose 1 cm: the target moves down by about fy 0.01 / Z
  EXPECT_NEAR(c1.x, cf.x, 0.5);
  EXPECT_NEAR(c1.y, cf.y, 0.5);
}

// One vibration model: the leader's (LeaderMotion, in TargetPose::offset_m, which every sensor
// sees). The camera adds no target motion of its own: a still scene seen from a still head
// covers the same pixels in every frame, and an offset in the pose moves the target by its
// projection. (The camera drew its own 3 mm per-frame vibration before, seen by no other sensor:
// docs/simulator/head-motion.md.)
TEST(CameraModel, TheTargetMovesOnlyWithItsPose) {
  const SensorRig rig = SensorRig::paper_default();
  CameraSimOptions opt;  // the defaults
  opt.width_px = 640;
  opt.height_px = 480;
  const auto thr = Propulsion{}.thrusters(Direction::kStraight);
  TargetPose pose;
  pose.y_m = 1.9;
  StereoCameraModel model(opt, Water::pool(), rig.camera, 3);
  Rng rng(3);
  CameraTruth a, b, c;
  model.render(Scene(PoolGeometry{}, TargetGeometry{}, pose), rig.T_world_head_iso(), 30.0, thr, rng, &a);
  model.render(Scene(PoolGeometry{}, TargetGeometry{}, pose), rig.T_world_head_iso(), 30.25, thr, rng, &b);
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(cv::countNonZero(a.target_mask[k]), 500) << k;
    EXPECT_EQ(cv::countNonZero(a.target_mask[k] != b.target_mask[k]), 0) << "eye " << k;
  }
  // 1 cm along +x: the target's image moves by fx 0.01 / Z (about 3 px here) to the right.
  TargetPose moved = pose;
  moved.offset_m = Eigen::Vector3d(0.01, 0.0, 0.0);
  const Scene scene1(PoolGeometry{}, TargetGeometry{}, moved);
  model.render(scene1, rig.T_world_head_iso(), 30.5, thr, rng, &c);
  EXPECT_FALSE(c.target_recast);  // within shift_limit_m: the cached layer is shifted
  const Eigen::Isometry3d T_opt_world = (rig.T_world_head_iso() * rig.camera.T_head_left_optical()).inverse();
  const Eigen::Vector3d X = T_opt_world * scene1.bounding_center();
  const double du = model.intrinsics().fx_px * (T_opt_world.linear() * moved.offset_m).x() / X.z();
  const cv::Moments m0 = cv::moments(a.target_mask[0], true), m1 = cv::moments(c.target_mask[0], true);
  const double shift_u = m1.m10 / m1.m00 - m0.m10 / m0.m00, shift_v = m1.m01 / m1.m00 - m0.m01 / m0.m00;
  std::printf("1 cm offset: target centroid moved (%.2f, %.2f) px, projection %.2f px\n", shift_u, shift_v, du);
  EXPECT_GT(std::abs(du), 2.0);
  // The mask is binary (the shifted layer's coverage >= 0.5): its centroid moves within half a
  // pixel of the sub-pixel shift.
  EXPECT_NEAR(shift_u, du, 0.5);
  EXPECT_NEAR(shift_v, 0.0, 0.5);
}

// Pins today's images: FNV-1a of the bytes of small renders of fixed scenes, both eyes, depth and
// mask included, over three frames of one model: the first casts everything; the second has
// the head raised 4 mm and the leader offset 2 mm (the cached target layer is shifted, the
// background re-cast, the caustics move on); the third raises the head 10 mm more within 10 ms
// (camera-motion blur). A refactoring of the renderer must keep every checksum; a physics change
// updates them and says why in its commit.
std::uint64_t fnv1a(std::uint64_t h, const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const auto* p = c.ptr<std::uint8_t>();
  for (std::size_t i = 0; i < c.total() * c.elemSize(); ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

std::uint64_t render_checksum(double x, double y, const Water& water, bool running, int* target_px) {
  const SensorRig rig = SensorRig::paper_default();
  CameraSimOptions opt;
  opt.width_px = 128;
  opt.height_px = 96;
  TargetPose pose;
  pose.x_m = x;
  pose.y_m = y;
  pose.heading_rad = 0.3;
  const std::array<ThrusterState, 2> off{};
  const auto thr = running ? Propulsion{}.thrusters(Direction::kLeft) : off;
  StereoCameraModel model(opt, water, rig.camera, 21);
  Rng rng = Rng::stream(21, 0, Stream::kCamera);
  std::uint64_t h = 0xcbf29ce484222325ull;
  *target_px = 0;
  const double times[3] = {30.0, 30.25, 30.26};
  const double heave_m[3] = {0.0, 0.004, 0.014};
  for (int f = 0; f < 3; ++f) {
    Eigen::Isometry3d head = rig.T_world_head_iso();
    head.translation().z() += heave_m[f];
    TargetPose p = pose;
    if (f > 0) p.offset_m = Eigen::Vector3d(0.002, 0.0, -0.001);
    CameraTruth truth;
    const StereoImages im = model.render(Scene(PoolGeometry{}, TargetGeometry{}, p), head, times[f], thr, rng, &truth);
    if (f > 0) EXPECT_FALSE(truth.target_recast) << "frame " << f << " should shift the cached target layer";
    for (const cv::Mat& m : {im.left, im.right, truth.depth_m[0], truth.depth_m[1], truth.target_mask[0], truth.target_mask[1]})
      h = fnv1a(h, m);
    *target_px += cv::countNonZero(truth.target_mask[0]) + cv::countNonZero(truth.target_mask[1]);
  }
  return h;
}

TEST(CameraModel, ImagesArePinned) {
  struct Case {
    const char* name;
    double x, y;
    bool river, running;
    std::uint64_t checksum;
  };
  const Case cases[] = {
      {"pool, near, running", 1.0, 0.7, false, true, 0x308f0ecfac9bf636ull},
      {"pool, far, running", 0.8, 2.9, false, true, 0xdfa88c71ba07233aull},
      {"pool, near, at rest", 1.1, 0.9, false, false, 0x23d7636c0a2cb5bfull},
      {"river, near, running", 1.0, 0.9, true, true, 0xb795b50aac991d74ull},
      {"pool, no leader in view", 1.0, 0.2, false, true, 0x54bbaa70f4cae4daull},  // behind the head
      {"river, no leader in view", 0.5, 0.1, true, false, 0x2314641f2d4513ebull},
  };
  for (const Case& c : cases) {
    int target_px = 0;
    const std::uint64_t h = render_checksum(c.x, c.y, c.river ? Water::river() : Water::pool(), c.running, &target_px);
    std::printf("%-26s 0x%016llxull, %d target pixels\n", c.name, static_cast<unsigned long long>(h), target_px);
    EXPECT_EQ(target_px == 0, std::string(c.name).find("no leader") != std::string::npos) << c.name;
    EXPECT_EQ(h, c.checksum) << c.name;
  }
}

// Writes the documentation images (docs/images/camera_*.png). Run with
//   trifuse_sim_tests --gtest_also_run_disabled_tests --gtest_filter='*WriteSampleImages*'
TEST(CameraModel, DISABLED_WriteSampleImages) {
  const auto paths = write_sample_images(std::string(TRIFUSE_SOURCE_DIR) + "/docs/images", 320, 240, 1);
  for (const auto& p : paths) {
    std::printf("wrote %s\n", p.c_str());
    EXPECT_TRUE(std::filesystem::exists(p));
  }
}

}  // namespace
}  // namespace trifuse::sim
