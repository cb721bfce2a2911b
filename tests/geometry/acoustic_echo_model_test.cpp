// AcousticEchoModel, the acoustic estimator's model of what a ranger hears: which parts of the
// leader a silent beam rules out, and which part an echo can come off (the first echo: the
// nearest audible surface inside the cone).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "geometry/acoustic_echo_model.hpp"
#include "geometry/acoustic_heading_fit.hpp"
#include "geometry/acoustic_heading_residuals.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {
namespace {

TEST(AcousticEchoModel, ASilentBeamRulesOutAPoseWithAPostInsideItsCone) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions off;
  off.silent_cone_excludes_posts = false;
  const AcousticEchoModel on_model(rig, AcousticTrilaterationOptions{}, EnvironmentMap::from_pool({}));
  const AcousticEchoModel off_model(rig, off, EnvironmentMap::from_pool({}));
  ASSERT_EQ(on_model.audible_parts().size(), 5u);
  ASSERT_EQ(off_model.audible_parts().size(), 3u);
  const double inner = on_model.beams()[0].half_angle_rad - 3.0 * M_PI / 180.0;  // beyond the margin
  std::optional<Eigen::Vector2d> found;
  for (double x = 0.3; x <= 1.7 && !found; x += 0.01)
    for (double y = 0.5; y <= 2.0 && !found; y += 0.01) {
      const Eigen::Vector2d xy(x, y);
      bool body = false;
      for (HullPart p : {HullPart::kHull, HullPart::kThrusterPort, HullPart::kThrusterStarboard})
        body = body || on_model.part_off_axis_rad(0, p, xy, 0.0) < on_model.beams()[0].half_angle_rad + 0.1;
      if (!body && on_model.part_off_axis_rad(0, HullPart::kPostPort, xy, 0.0) < inner) found = xy;
    }
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(on_model.audible_part_inside_cone(0, *found, 0.0));
  EXPECT_FALSE(off_model.audible_part_inside_cone(0, *found, 0.0));

  // Beam 0 heard the wall, the other three something the pose may explain.
  const Eigen::VectorXd ranges = Eigen::Vector4d(3.5, 1.0, 1.0, 1.0);
  const std::vector<EchoClass> classes = {EchoClass::kBackground, EchoClass::kCandidate, EchoClass::kCandidate,
                                          EchoClass::kCandidate};
  const AcousticCalibration cal = default_calibration(AcousticTrilaterationOptions{}, 4);
  int v_on = -1, v_off = -1;
  const double s_on = score_pose(on_model, cal, ranges, classes, *found, 0.0, nullptr, &v_on);
  const double s_off = score_pose(off_model, cal, ranges, classes, *found, 0.0, nullptr, &v_off);
  EXPECT_EQ(v_on, 1);
  EXPECT_EQ(v_off, 0);
  EXPECT_DOUBLE_EQ(s_on - s_off, AcousticTrilaterationOptions{}.outlier_cost);

  // The solver sees it too: the silent beam's post constraints, one of them violated there.
  HeadingFit fit;
  fit.xy = *found;
  fit.association.assign(4, std::nullopt);
  const HeadingResiduals r_on = heading_fit_residuals(on_model, fit, &classes);
  const HeadingResiduals r_off = heading_fit_residuals(off_model, fit, &classes);
  ASSERT_EQ(r_on.cones.size(), 5u);
  ASSERT_EQ(r_off.cones.size(), 3u);
  double post = 0.0, body = 0.0;
  for (const BeamConeCost& c : r_on.cones) {
    double res = 0.0;
    c(found->data(), &res);
    (is_body_part(c.part) ? body : post) += res;
  }
  EXPECT_EQ(body, 0.0);
  EXPECT_GT(post, 1.0);
}

// A leader pose at which ranger 1's cone holds a frame post at least 0.1 m behind the hull, and
// `hull_ok(xy, heading)` holds: the first found over `headings` and the near half of the pool.
struct PostBehindHull {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double post_range_m = 0.0;
};
std::optional<PostBehindHull> find_post_behind_hull(const AcousticEchoModel& m, const std::vector<double>& headings,
                                                    double step_m,
                                                    const std::function<bool(const Eigen::Vector2d&, double)>& hull_ok) {
  for (double h : headings)
    for (double x = 0.6; x <= 1.4; x += step_m)
      for (double y = 0.3; y <= 1.5; y += step_m) {
        const Eigen::Vector2d xy(x, y);
        if (!hull_ok(xy, h)) continue;
        const double hull = m.part_range_m(1, HullPart::kHull, xy, h);
        for (HullPart post : {HullPart::kPostPort, HullPart::kPostStarboard}) {
          const double r = m.part_range_m(1, post, xy, h);
          if (m.part_off_axis_rad(1, post, xy, h) <= m.beams()[1].half_angle_rad && r >= hull + 0.1)
            return PostBehindHull{xy, h, r};
        }
      }
  return std::nullopt;
}

// With first_echo_nearest an echo at a post's range is not the post's when an audible part
// surely inside the cone (the hull, here) lies nearer by more than the association gate: that
// part would have answered first. Without it the echo is matched to whichever part fits.
TEST(AcousticEchoModel, AnEchoDoesNotComeOffAPartBehindOneSurelyInTheCone) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions off;
  off.first_echo_nearest = false;
  const AcousticEchoModel on_model(rig, AcousticTrilaterationOptions{}, EnvironmentMap::from_pool({}));
  const AcousticEchoModel off_model(rig, off, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(AcousticTrilaterationOptions{}, 4);
  const double half = on_model.beams()[1].half_angle_rad, margin = 1.5 * M_PI / 180;
  // A pose where ranger 1's cone holds the hull well inside and a post inside too, farther by
  // more than the gate (0.03 m + 4 sigma).
  const auto found = find_post_behind_hull(on_model, {M_PI / 4, -M_PI / 4}, 0.01, [&](const Eigen::Vector2d& xy, double h) {
    return on_model.part_off_axis_rad(1, HullPart::kHull, xy, h) <= half - 2 * margin;
  });
  ASSERT_TRUE(found.has_value());
  const Eigen::Vector2d xy = found->xy;
  const double heading = found->heading_rad, post_range = found->post_range_m;
  const auto a_off = off_model.associate(1, post_range, xy, heading, cal, 0.03);
  ASSERT_TRUE(a_off.has_value());
  EXPECT_FALSE(is_body_part(a_off->part));
  EXPECT_NEAR(a_off->model_range_m, post_range, 1e-12);
  EXPECT_FALSE(on_model.associate(1, post_range, xy, heading, cal, 0.03).has_value());
  // The hull's own range is matched to the hull either way.
  const double hull = on_model.part_range_m(1, HullPart::kHull, xy, heading);
  const auto a_on = on_model.associate(1, hull, xy, heading, cal, 0.03);
  ASSERT_TRUE(a_on.has_value());
  EXPECT_TRUE(is_body_part(a_on->part));
}

// A part nearer than the ranger's minimum range is not heard, so it answers nothing first: an
// echo off a post behind it is still the post's. (A frame whose posts stand 2 cm beside the
// axis, so that one is inside the cone behind the hull.)
TEST(AcousticEchoModel, APartInsideTheRangersBlankingDistanceDoesNotHideThePartBehindIt) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions o;
  o.hull.post_lateral_m = 0.02;
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(AcousticTrilaterationOptions{}, 4);
  const AcousticBeam& beam = model.beams()[1];
  const double margin = 1.5 * M_PI / 180;
  std::vector<double> headings;
  for (int k = -18; k <= 18; ++k) headings.push_back(k * M_PI / 36);
  // The hull surely in the cone but inside the blanking distance, no thruster heard in front of the post.
  const auto found = find_post_behind_hull(model, headings, 0.005, [&](const Eigen::Vector2d& xy, double h) {
    if (model.part_range_m(1, HullPart::kHull, xy, h) >= beam.min_range_m ||
        model.part_off_axis_rad(1, HullPart::kHull, xy, h) > beam.half_angle_rad - 2 * margin)
      return false;
    for (HullPart p : {HullPart::kThrusterPort, HullPart::kThrusterStarboard})
      if (model.part_range_m(1, p, xy, h) >= beam.min_range_m &&
          model.part_off_axis_rad(1, p, xy, h) < beam.half_angle_rad + margin)
        return false;
    return true;
  });
  ASSERT_TRUE(found.has_value());
  const auto a = model.associate(1, found->post_range_m, found->xy, found->heading_rad, cal, 0.03);
  ASSERT_TRUE(a.has_value());
  EXPECT_FALSE(is_body_part(a->part));
}

// associations() lists every part that may ring the beam and explains the echo within the gate;
// associate() picks the nearest of them in corrected range, with the same numbers.
TEST(AcousticEchoModel, AssociationsListEveryPartAssociatePicksFrom) {
  const SensorRig rig = SensorRig::paper_default();
  const AcousticTrilaterationOptions o;
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(o, rig.rangers.size());
  int several = 0, checked = 0;
  for (double x = 0.7; x <= 1.3; x += 0.05)
    for (double y = 0.65; y <= 1.2; y += 0.05)
      for (double heading : {0.785398, 0.0, -0.785398})
        for (int ranger = 0; ranger < 4; ++ranger) {
          const Eigen::Vector2d xy(x, y);
          const double range = model.part_range_m(ranger, HullPart::kHull, xy, heading) + 0.01;
          const auto best = model.associate(ranger, range, xy, heading, cal, o.association_gate_m);
          const auto all = model.associations(ranger, range, xy, heading, cal, o.association_gate_m);
          ASSERT_EQ(best.has_value(), !all.empty());
          if (!best) continue;
          ++checked;
          several += all.size() > 1 ? 1 : 0;
          double nearest = std::numeric_limits<double>::infinity();
          bool listed = false;
          for (const EchoAssociation& a : all) {
            const double err = std::abs(a.corrected_range_m - a.model_range_m);
            EXPECT_LE(err, o.association_gate_m + o.association_gate_sigma * a.sigma_m);
            nearest = std::min(nearest, err);
            listed = listed || (a.part == best->part && a.model_range_m == best->model_range_m &&
                                a.corrected_range_m == best->corrected_range_m && a.sigma_m == best->sigma_m);
          }
          EXPECT_TRUE(listed);
          EXPECT_DOUBLE_EQ(std::abs(best->corrected_range_m - best->model_range_m), nearest);
        }
  EXPECT_GT(checked, 100);
  EXPECT_GT(several, 10);
}

// With a cone slack, associations() lists the parts that would explain an echo were the cone
// that much wider: each outside the cone's edge (half angle + margin) and within the slack,
// within the gate, and none of them a part the cone itself already holds.
TEST(AcousticEchoModel, WithAConeSlackAssociationsListThePartsBesideTheCone) {
  const SensorRig rig = SensorRig::paper_default();
  const AcousticTrilaterationOptions o;
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(o, rig.rangers.size());
  const double slack = 4.5 * M_PI / 180.0, margin = o.cone_margin_deg * M_PI / 180.0;
  int beside = 0, own = 0;
  for (double x = 0.7; x <= 1.3; x += 0.05)
    for (double y = 0.65; y <= 1.2; y += 0.05)
      for (double heading : {0.785398, 0.0, -0.785398})
        for (int ranger = 0; ranger < 4; ++ranger)
          for (int k = 0; k < kHullPartCount; ++k) {
            const Eigen::Vector2d xy(x, y);
            const auto part = static_cast<HullPart>(k);
            const double range = model.part_range_m(ranger, part, xy, heading);
            const auto in_cone = model.associations(ranger, range, xy, heading, cal, o.association_gate_m);
            const auto wider = model.associations(ranger, range, xy, heading, cal, o.association_gate_m, slack);
            const double half = model.beams()[static_cast<std::size_t>(ranger)].half_angle_rad;
            for (const EchoAssociation& a : wider) {
              ++beside;
              const double off = model.part_off_axis_rad(ranger, a.part, xy, heading);
              EXPECT_GT(off, half + margin - 1e-9);
              EXPECT_LT(off, half + margin + slack + 1e-9);
              EXPECT_LE(std::abs(a.corrected_range_m - a.model_range_m), o.association_gate_m + o.association_gate_sigma * a.sigma_m);
              for (const EchoAssociation& b : in_cone) EXPECT_NE(a.part, b.part);
            }
            // The part itself, beside the cone by less than the slack, is listed unless an
            // audible part surely inside the cone (and within the range limits) is nearer by
            // more than the gate: the first echo would be that one's.
            const AcousticBeam& b = model.beams()[static_cast<std::size_t>(ranger)];
            bool hidden = false;
            for (HullPart p : model.audible_parts()) {
              const double r = model.part_range_m(ranger, p, xy, heading);
              hidden = hidden || (model.part_off_axis_rad(ranger, p, xy, heading) < half - margin && r >= b.min_range_m &&
                                  r <= b.max_range_m && r < range - o.association_gate_m);
            }
            const double off = model.part_off_axis_rad(ranger, part, xy, heading);
            if (off > half + margin + 1e-6 && off < half + margin + slack - 1e-6 && !hidden && ++own)
              EXPECT_TRUE(std::any_of(wider.begin(), wider.end(), [&](const EchoAssociation& a) { return a.part == part; }))
                  << "part " << k << " at " << xy.transpose() << " heading " << heading;
          }
  EXPECT_GT(beside, 100);
  EXPECT_GT(own, 50);
}

}  // namespace
}  // namespace trifuse::geometry
