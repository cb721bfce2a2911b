// The acoustic estimator's search for one heading hypothesis (acoustic_heading_fit): its starting
// points, here those where two beams' echoes come off the same frame post (post_seeds) or one
// beam's off the body and another's off a post (mixed_post_seeds), and the other optima of an
// echo that two body parts explain or whose part lies beside its beam's cone
// (association_alternatives), on echoes the estimator's own model predicts for a leader beside
// the head.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/acoustic_echo_model.hpp"
#include "geometry/acoustic_heading_fit.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Each ranger's first echo by the model: the nearest part 1 deg or more inside its cone, else
// its background's first surface. `post_rangers` counts the rangers whose echo is a post's.
Eigen::VectorXd model_echoes(const AcousticEchoModel& m, const Eigen::Vector2d& xy, double heading,
                             int& post_rangers) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(m.beams().size()));
  post_rangers = 0;
  for (std::size_t i = 0; i < m.beams().size(); ++i) {
    const int ri = static_cast<int>(i);
    double best = std::numeric_limits<double>::infinity();
    bool post = false;
    for (int k = 0; k < kHullPartCount; ++k) {
      const auto part = static_cast<HullPart>(k);
      if (m.part_off_axis_rad(ri, part, xy, heading) > m.beams()[i].half_angle_rad - kDeg) continue;
      const double range = m.part_range_m(ri, part, xy, heading);
      if (range < best) best = range, post = !is_body_part(part);
    }
    post_rangers += std::isfinite(best) && post ? 1 : 0;
    r[static_cast<Eigen::Index>(i)] = std::isfinite(best) ? best : m.beams()[i].background.nearest_m;
  }
  return r;
}

// A leader turned right at x 0.8, y 0.7 (the quick grid's x080_y070_R): two beams hear its
// starboard post, one its hull, one the wall. The reference-point seeds assume every echo is the
// body's; a post seed starts at the pose.
TEST(AcousticHeadingFit, APostHeardByTwoBeamsSeedsTheTurnedLeaderBesideTheHead) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions off;
  off.post_seeds = false;
  const AcousticEchoModel on_model(rig, AcousticTrilaterationOptions{}, EnvironmentMap::from_pool({}));
  const AcousticEchoModel off_model(rig, off, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(AcousticTrilaterationOptions{}, rig.rangers.size());
  const Eigen::Vector2d truth(0.8, 0.7);
  const double heading = -45 * kDeg;
  int post_rangers = 0;
  const Eigen::VectorXd ranges = model_echoes(on_model, truth, heading, post_rangers);
  ASSERT_GE(post_rangers, 2);
  std::vector<EchoClass> classes;
  ASSERT_FALSE(on_model.classify(RangeReadings{ranges, Eigen::VectorXd::Zero(ranges.size())}, classes));
  ASSERT_GE(std::count(classes.begin(), classes.end(), EchoClass::kCandidate), 3);

  const SeedPositions on_seeds = seed_positions(on_model, ranges, classes);
  const SeedPositions off_seeds = seed_positions(off_model, ranges, classes);
  EXPECT_TRUE(off_seeds.post_points.empty());
  ASSERT_FALSE(on_seeds.post_points.empty());
  EXPECT_EQ(on_seeds.points.size(), off_seeds.points.size());
  // One post point is where that post stands, and behind it, at the truth's heading, the leader.
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& axis : on_seeds.post_points)
    for (HullPart post : {HullPart::kPostPort, HullPart::kPostStarboard})
      nearest = std::min(nearest, (SeedPositions::behind_post(on_model.options().hull, post, axis, HeadingAxes(heading)) - truth).norm());
  EXPECT_LT(nearest, 1e-6);

  // Scored, that seed explains every echo: it pins the pose, and the sweep is skipped. Without
  // the post seeds no reference-point intersection does, and the heading sweeps.
  const RankedSeeds on = rank_seeds(on_model, cal, ranges, classes, heading, on_seeds);
  const RankedSeeds sweep = rank_seeds(off_model, cal, ranges, classes, heading, off_seeds);
  EXPECT_LE(on.seeds.size(), on_seeds.points.size() + 2 * on_seeds.post_points.size());
  EXPECT_GT(sweep.seeds.size(), off_seeds.points.size() + 10);
  const HeadingFit& best = on.seeds[on.order.front()].second;
  EXPECT_LT((best.xy - truth).norm(), 1e-3) << best.xy.transpose();
  EXPECT_LT(on.best_score(), 0.1);
  EXPECT_GT(sweep.seeds[sweep.order.front()].first, 0.1);
  const HeadingFit fit = refine_seeds(on_model, cal, ranges, classes, on, false);
  ASSERT_TRUE(fit.solved);
  EXPECT_LT((fit.xy - truth).norm(), 1e-3) << fit.xy.transpose();
}

// The same leader with one beam on its hull and another on its post: without the two-post
// seeds, the body-post seeds (mixed_post_seeds) start at the pose, the hull's echo offset
// corrected at the intersection; with neither, no seed explains every echo.
TEST(AcousticHeadingFit, OneBeamOnTheHullAndAnotherOnAPostSeedTheTurnedLeaderBesideTheHead) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions mixed, neither;
  mixed.post_seeds = neither.post_seeds = false;
  neither.mixed_post_seeds = false;
  ASSERT_TRUE(mixed.mixed_post_seeds);
  const AcousticEchoModel mixed_model(rig, mixed, EnvironmentMap::from_pool({}));
  const AcousticEchoModel neither_model(rig, neither, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(mixed, rig.rangers.size());
  const Eigen::Vector2d truth(0.8, 0.7);
  const double heading = -45 * kDeg;
  int post_rangers = 0;
  Eigen::VectorXd ranges = model_echoes(mixed_model, truth, heading, post_rangers);
  ASSERT_GE(post_rangers, 2);
  // As in the quick data, beam 0 hears the hull, 0.9 deg beyond its nominal edge (within the
  // cone's margin), where the model's first echo, 1 deg inside, is the far post's.
  ranges[0] = mixed_model.part_range_m(0, HullPart::kHull, truth, heading);
  std::vector<EchoClass> classes;
  ASSERT_FALSE(mixed_model.classify(RangeReadings{ranges, Eigen::VectorXd::Zero(ranges.size())}, classes));
  const auto candidates = std::count(classes.begin(), classes.end(), EchoClass::kCandidate);
  ASSERT_GE(candidates, 3);
  const SeedPositions seeds = seed_positions(mixed_model, ranges, classes);
  ASSERT_EQ(seeds.circles.size(), static_cast<std::size_t>(candidates));

  const RankedSeeds with = rank_seeds(mixed_model, cal, ranges, classes, heading, seeds);
  const RankedSeeds without = rank_seeds(neither_model, cal, ranges, classes, heading, seeds);
  EXPECT_GT(with.seeds.size(), without.seeds.size());
  const HeadingFit& best = with.seeds[with.order.front()].second;
  EXPECT_LT((best.xy - truth).norm(), 2e-3) << best.xy.transpose();
  EXPECT_LT(with.best_score(), 0.1);
  EXPECT_EQ(std::count_if(best.association.begin(), best.association.end(), [](const auto& a) { return a.has_value(); }),
            candidates);
  EXPECT_GT(without.best_score(), 0.1);
  const HeadingFit fit = refine_seeds(mixed_model, cal, ranges, classes, with, false);
  ASSERT_TRUE(fit.solved);
  EXPECT_LT((fit.xy - truth).norm(), 1e-3) << fit.xy.transpose();
}

// A fit stuck where the post that rang one beam lies just beside that beam's cone leaves its
// echo unexplained (the pose the quick data's x080_y070_R frames converged to: two echoes fit
// exactly, the third does not associate). Its alternative beside the cone pulls the post in
// and explains all three at the truth; without the slack there is none.
TEST(AcousticHeadingFit, AnEchoWhosePartLiesBesideTheConeGivesTheAlternativeThatExplainsIt) {
  const SensorRig rig = SensorRig::paper_default();
  const AcousticTrilaterationOptions o;
  ASSERT_GT(o.alternative_cone_slack_deg, 0.0);
  AcousticTrilaterationOptions tight = o;
  tight.alternative_cone_slack_deg = 0.0;
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  const AcousticEchoModel tight_model(rig, tight, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(o, rig.rangers.size());
  const Eigen::Vector2d truth(0.8, 0.7);
  const double heading = -45 * kDeg;
  int post_rangers = 0;
  const Eigen::VectorXd ranges = model_echoes(model, truth, heading, post_rangers);
  std::vector<EchoClass> classes;
  ASSERT_FALSE(model.classify(RangeReadings{ranges, Eigen::VectorXd::Zero(ranges.size())}, classes));
  const auto candidates = std::count(classes.begin(), classes.end(), EchoClass::kCandidate);
  // Move the leader along +x until one candidate's echo no longer associates while its part
  // (a post) is beside that beam's cone by less than the slack, every other echo still explained.
  const double edge_slack = (o.cone_margin_deg + o.alternative_cone_slack_deg) * kDeg;
  HeadingFit stuck;
  int lost = -1;
  for (double dx = 0.002; dx < 0.04 && lost < 0; dx += 0.001) {
    HeadingFit f;
    f.heading_rad = heading;
    f.xy = truth + Eigen::Vector2d(dx, 0.0);
    f.score = score_pose(model, cal, ranges, classes, f.xy, heading, &f.association, &f.cone_violations);
    int unexplained = -1, n = 0;
    for (std::size_t i = 0; i < classes.size(); ++i)
      if (classes[i] == EchoClass::kCandidate) f.association[i] ? ++n : (unexplained = static_cast<int>(i));
    if (n != candidates - 1 || unexplained < 0) continue;
    const double off = model.part_off_axis_rad(unexplained, HullPart::kPostStarboard, f.xy, heading);
    if (off > model.beams()[static_cast<std::size_t>(unexplained)].half_angle_rad + edge_slack) continue;
    f.solved = true;
    f.target_echoes = n;
    stuck = f;
    lost = unexplained;
  }
  ASSERT_GE(lost, 0);
  EXPECT_TRUE(association_alternatives(tight_model, cal, ranges, classes, stuck).empty());
  const auto alternatives = association_alternatives(model, cal, ranges, classes, stuck);
  ASSERT_FALSE(alternatives.empty());
  const auto at_truth = std::min_element(alternatives.begin(), alternatives.end(),
                                         [](const HeadingFit& a, const HeadingFit& b) { return a.score < b.score; });
  EXPECT_LT(at_truth->score, stuck.score - 5.0);
  EXPECT_LT((at_truth->xy - truth).norm(), 1e-3) << at_truth->xy.transpose();
  ASSERT_TRUE(at_truth->association[static_cast<std::size_t>(lost)].has_value());
  EXPECT_EQ(at_truth->association[static_cast<std::size_t>(lost)]->part, HullPart::kPostStarboard);
  EXPECT_EQ(at_truth->target_echoes, candidates);
}

// Near the head a beam may hear the hull or a thruster within the gate of each other. Fitted on
// the model's own echoes, the heading converges to the truth; its alternatives are the other
// optima, each with that echo off the other body part, at a pose of its own and explaining the
// echoes worse than the truth does.
TEST(AcousticHeadingFit, AnEchoTwoBodyPartsExplainGivesAnOptimumForEach) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions o;
  ASSERT_EQ(o.association_alternatives, AssociationAlternatives::kBody);
  o.alternative_cone_slack_deg = 0.0;  // only the body's alternatives here (the one above has those beside the cones)
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  AcousticTrilaterationOptions none_options;
  none_options.association_alternatives = AssociationAlternatives::kNone;
  const AcousticEchoModel none(rig, none_options, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(o, rig.rangers.size());
  int cases = 0, with_alternatives = 0;
  for (double x : {0.8, 0.9, 1.0, 1.1, 1.2})
    for (double y : {0.7, 0.8, 0.9})
      for (double heading : {45 * kDeg, 0.0, -45 * kDeg}) {
        const Eigen::Vector2d truth(x, y);
        int post_rangers = 0;
        const Eigen::VectorXd ranges = model_echoes(model, truth, heading, post_rangers);
        std::vector<EchoClass> classes;
        ASSERT_FALSE(model.classify(RangeReadings{ranges, Eigen::VectorXd::Zero(ranges.size())}, classes));
        if (std::count(classes.begin(), classes.end(), EchoClass::kCandidate) < 3) continue;
        const HeadingFit fit = fit_heading(model, cal, ranges, classes, heading, seed_positions(model, ranges, classes), false);
        if (!fit.solved || (fit.xy - truth).norm() > 1e-3) continue;
        ++cases;
        EXPECT_TRUE(association_alternatives(none, cal, ranges, classes, fit).empty());
        const auto alternatives = association_alternatives(model, cal, ranges, classes, fit);
        with_alternatives += alternatives.empty() ? 0 : 1;
        for (const HeadingFit& a : alternatives) {
          SCOPED_TRACE(::testing::Message() << "truth " << truth.transpose() << " heading " << heading / kDeg);
          ASSERT_TRUE(a.solved);
          EXPECT_DOUBLE_EQ(a.heading_rad, heading);
          EXPECT_GT((a.xy - fit.xy).norm(), 1e-3);
          EXPECT_GE(a.score, fit.score);
          // One echo's body part differs; the association is the one score_pose gives at its pose.
          int changed = 0;
          for (std::size_t i = 0; i < a.association.size(); ++i)
            if (a.association[i] && fit.association[i] && a.association[i]->part != fit.association[i]->part) {
              EXPECT_TRUE(is_body_part(a.association[i]->part) && is_body_part(fit.association[i]->part));
              ++changed;
            }
          EXPECT_GE(changed, 1);
          std::vector<std::optional<EchoAssociation>> again;
          EXPECT_DOUBLE_EQ(score_pose(model, cal, ranges, classes, a.xy, heading, &again), a.score);
          for (std::size_t i = 0; i < again.size(); ++i) {
            ASSERT_EQ(again[i].has_value(), a.association[i].has_value());
            if (again[i]) EXPECT_EQ(again[i]->part, a.association[i]->part);
          }
        }
      }
  EXPECT_GE(cases, 10);
  EXPECT_GE(with_alternatives, 5);
}

}  // namespace
}  // namespace trifuse::geometry
