// acoustic_trilateration on synthetic ranges from the test's own simple geometry: a leader whose
// tail is a flat disc facing the follower, heard by the beams whose cone holds it, the end wall
// (3.5 m ahead) heard by the others.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "geometry/acoustic_echo_model.hpp"
#include "geometry/acoustic_heading_fit.hpp"
#include "geometry/acoustic_heading_residuals.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"
#include "trifuse/geometry/geometry_estimators.hpp"

namespace trifuse::geometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The test's leader: a vertical disc of radius 5.5 cm at the head's depth, facing -y (heading 0).
double disc_range(const Eigen::Vector3d& s, const Eigen::Vector2d& centre, double z) {
  const double lateral = std::max(0.0, std::abs(std::hypot(s.x() - centre.x(), s.z() - z)) - 0.055);
  return std::hypot(centre.y() - s.y(), lateral);
}

struct Scene {
  SensorRig rig = SensorRig::paper_default();
  // Ranges for a leader at `xy` (heading 0): the disc where it is inside the cone, else the end wall.
  Observation observe(const Eigen::Vector2d& xy, std::vector<bool>* heard = nullptr) const {
    const Eigen::Isometry3d T = rig.T_world_head_iso();
    const double z = T.translation().z();
    Observation obs;
    RangeReadings r;
    r.range_m.resize(static_cast<Eigen::Index>(rig.rangers.size()));
    r.age_s = Eigen::VectorXd::Zero(r.range_m.size());
    for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
      const Eigen::Vector3d s = T * rig.rangers[i].position_head_m, a = T.linear() * rig.rangers[i].axis_head();
      const Eigen::Vector3d nearest(std::clamp(s.x(), xy.x() - 0.055, xy.x() + 0.055), xy.y(), z);
      const double off = std::acos((nearest - s).normalized().dot(a)) * 180 / M_PI;
      const bool in = off <= rig.rangers[i].half_angle_deg - 1.0;
      r.range_m[static_cast<Eigen::Index>(i)] = in ? disc_range(s, xy, z) : 4.0 - s.y();
      if (heard) heard->push_back(in);
    }
    obs.ranges = r;
    return obs;
  }
};

// The estimator's options for the test's leader: a disc without the frame's posts (no echo comes
// off a post, and a beam's silence says nothing about where posts would be).
AcousticTrilaterationOptions disc_options() {
  AcousticTrilaterationOptions o;
  o.hull.model_posts = false;
  return o;
}

AcousticTrilaterationOptions straight_only() {
  AcousticTrilaterationOptions o = disc_options();
  o.heading_hypotheses_deg = {0.0};
  return o;
}

TEST(AcousticTrilateration, RecoversALeaderHeardByThreeBeams) {
  Scene scene;
  AcousticTrilateration est("acoustic", scene.rig, straight_only());
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0.95, 2.0), Eigen::Vector2d(1.05, 1.0), Eigen::Vector2d(1.1, 2.9)}) {
    std::vector<bool> heard;
    const Estimate e = est.estimate(scene.observe(truth, &heard));
    ASSERT_GE(std::count(heard.begin(), heard.end(), true), 3) << truth.transpose();
    ASSERT_TRUE(e.valid) << e.invalid_reason;
    EXPECT_LT((e.position_world_m - truth).norm(), 0.03) << "truth " << truth.transpose() << " got " << e.position_world_m.transpose();
    EXPECT_TRUE(e.covariance_m2.allFinite());
    EXPECT_NEAR(e.covariance_m2(0, 1), e.covariance_m2(1, 0), 1e-15);
    EXPECT_GT(e.covariance_m2.determinant(), 0.0);
    EXPECT_GT(e.covariance_m2(0, 0), 0.0);
    // One heading hypothesis carries no evidence about the direction: uniform, d = 0.5.
    EXPECT_NEAR(e.direction_prob[0], 1.0 / 3, 1e-12);
    EXPECT_NEAR(e.d, 0.5, 1e-12);
  }
}

TEST(AcousticTrilateration, WithEveryHeadingHypothesisTheEstimateStaysNearAndHonest) {
  Scene scene;
  AcousticTrilateration est("acoustic", scene.rig, disc_options());
  const Eigen::Vector2d truth(0.95, 2.0);
  const Estimate e = est.estimate(scene.observe(truth));
  ASSERT_TRUE(e.valid) << e.invalid_reason;
  const Eigen::Vector2d err = e.position_world_m - truth;
  EXPECT_LT(err.norm(), 0.25);
  EXPECT_LT(err.dot(e.covariance_m2.inverse() * err), 13.8);  // inside the 99.9 % ellipse
  EXPECT_NEAR(e.direction_prob[0] + e.direction_prob[1] + e.direction_prob[2], 1.0, 1e-9);
  EXPECT_NEAR(e.d, e.direction_prob[2] + 0.5 * e.direction_prob[1], 1e-12);
}

TEST(AcousticTrilateration, PruningTheHeadingsFarBehindKeepsTheEstimateAndDecidesTheirDirection) {
  Scene scene;
  AcousticTrilaterationOptions every = disc_options();
  every.heading_prune_cost = std::numeric_limits<double>::infinity();
  AcousticTrilaterationOptions only_best = disc_options();
  only_best.heading_prune_cost = 0.0;
  AcousticTrilateration pruned("acoustic", scene.rig, disc_options());
  AcousticTrilateration all("acoustic", scene.rig, every);
  AcousticTrilateration best("acoustic", scene.rig, only_best);
  int decided = 0;
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0.95, 2.0), Eigen::Vector2d(1.05, 1.0), Eigen::Vector2d(1.1, 2.9),
                                       Eigen::Vector2d(0.9, 1.5), Eigen::Vector2d(1.0, 0.8)}) {
    const Observation obs = scene.observe(truth);
    const Estimate a = all.estimate(obs), p = pruned.estimate(obs), b = best.estimate(obs);
    ASSERT_TRUE(a.valid && p.valid && b.valid) << truth.transpose();
    // The default margin (15) prunes only hypotheses that could not carry weight: same estimate.
    EXPECT_LT((a.position_world_m - p.position_world_m).norm(), 1e-9) << truth.transpose();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.direction_prob[k], p.direction_prob[k], 1e-6) << truth.transpose();
    // With no margin only the best seed's heading is refined; the pruned ones get probability 0,
    // not a uniform "unknown".
    const double top = *std::max_element(b.direction_prob.begin(), b.direction_prob.end());
    decided += top == 1.0;
    EXPECT_TRUE(top == 1.0 || std::abs(top - 1.0 / 3) < 1e-12) << truth.transpose();
  }
  EXPECT_GT(decided, 0);
}

TEST(AcousticTrilateration, WherePairwiseSeedsExplainEveryEchoTheSweepIsSkippedAndTheEstimateStaysAsNearAndHonest) {
  Scene scene;
  AcousticTrilaterationOptions always = disc_options();
  always.sweep_skip_score = 0.0;
  const AcousticEchoModel skipping(scene.rig, disc_options(), EnvironmentMap::from_pool({}));
  const AcousticEchoModel sweeping(scene.rig, always, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(disc_options(), scene.rig.rangers.size());
  AcousticTrilateration fast("acoustic", scene.rig, disc_options()), full("acoustic", scene.rig, always);
  int skipped = 0;
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0.95, 2.0), Eigen::Vector2d(1.05, 1.0), Eigen::Vector2d(1.1, 2.9),
                                       Eigen::Vector2d(0.9, 1.5), Eigen::Vector2d(1.0, 0.8)}) {
    const Observation obs = scene.observe(truth);
    std::vector<EchoClass> classes;
    ASSERT_FALSE(skipping.classify(*obs.ranges, classes));
    const SeedPositions seeds = seed_positions(skipping, obs.ranges->range_m, classes);
    ASSERT_GT(seeds.radius_m, 0.0);
    const RankedSeeds a = rank_seeds(skipping, cal, obs.ranges->range_m, classes, 0.0, seeds);
    const RankedSeeds b = rank_seeds(sweeping, cal, obs.ranges->range_m, classes, 0.0, seeds);
    // The full ranking is the sweep, then the pairwise seeds; the skipping one stops after them.
    ASSERT_GT(b.seeds.size(), seeds.points.size() + 10) << truth.transpose();
    const bool skip = a.seeds.size() <= seeds.points.size();
    skipped += skip;
    if (!skip) EXPECT_EQ(a.seeds.size(), b.seeds.size()) << truth.transpose();
    const Estimate e = fast.estimate(obs), f = full.estimate(obs);
    ASSERT_TRUE(e.valid && f.valid) << truth.transpose();
    // Laterally the flat disc's pose lies in a shallow valley (the rangers are 18 cm apart), and
    // the two searches may stop at different points of it (the association alternatives mix
    // poses along it too: at 2.9 m the lateral SD is over 20 cm): the skipping estimate must be
    // as near in range, as near overall within a centimetre, and as honest as the full one, and
    // inside the full one's 99.9 % ellipse.
    const Eigen::Vector2d err = e.position_world_m - truth, diff = e.position_world_m - f.position_world_m;
    EXPECT_LT(std::abs(err.y()), 0.04) << truth.transpose();
    EXPECT_LT(err.norm(), (f.position_world_m - truth).norm() + 0.01) << truth.transpose();
    EXPECT_LT(err.dot(e.covariance_m2.inverse() * err), 13.8) << truth.transpose();
    EXPECT_LT(diff.dot(f.covariance_m2.inverse() * diff), 13.8) << truth.transpose();
  }
  EXPECT_GE(skipped, 3);
}

// start_skip_score: once a refined start pins the pose (every candidate echo, 3 or more,
// explained below the score) the heading's other starts are not refined. The result is then
// exactly the one-start result, and otherwise exactly the every-start result.
TEST(AcousticTrilateration, AStartThatPinsThePoseEndsTheHeadingsRefinement) {
  Scene scene;
  AcousticTrilaterationOptions every = disc_options(), one = disc_options();
  every.start_skip_score = 0.0;
  one.starts = 1;
  const AcousticEchoModel skipping(scene.rig, disc_options(), EnvironmentMap::from_pool({}));
  const AcousticEchoModel all_starts(scene.rig, every, EnvironmentMap::from_pool({}));
  const AcousticEchoModel one_start(scene.rig, one, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(disc_options(), scene.rig.rangers.size());
  const double skip = AcousticTrilaterationOptions{}.start_skip_score;
  int pinned = 0, open = 0, saved = 0;
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0.95, 2.0), Eigen::Vector2d(1.05, 1.0), Eigen::Vector2d(1.1, 2.9),
                                       Eigen::Vector2d(0.9, 1.5), Eigen::Vector2d(1.0, 0.8)}) {
    const Observation obs = scene.observe(truth);
    std::vector<EchoClass> classes;
    ASSERT_FALSE(skipping.classify(*obs.ranges, classes));
    const auto candidates = std::count(classes.begin(), classes.end(), EchoClass::kCandidate);
    const SeedPositions seeds = seed_positions(skipping, obs.ranges->range_m, classes);
    for (double heading : {-M_PI / 4, 0.0, M_PI / 4}) {
      const RankedSeeds r = rank_seeds(skipping, cal, obs.ranges->range_m, classes, heading, seeds);
      const HeadingFit s = refine_seeds(skipping, cal, obs.ranges->range_m, classes, r, false);
      const HeadingFit a = refine_seeds(all_starts, cal, obs.ranges->range_m, classes, r, false);
      const HeadingFit f = refine_seeds(one_start, cal, obs.ranges->range_m, classes, r, false);
      ASSERT_TRUE(s.solved && a.solved && f.solved) << truth.transpose() << " heading " << heading;
      const bool pins = candidates >= 3 && f.target_echoes == candidates && f.score < skip;
      (pins ? pinned : open) += 1;
      const HeadingFit& expected = pins ? f : a;
      EXPECT_EQ(s.xy, expected.xy) << truth.transpose() << " heading " << heading;
      EXPECT_EQ(s.score, expected.score) << truth.transpose() << " heading " << heading;
      EXPECT_EQ(s.refined_starts, pins ? 1 : a.refined_starts) << truth.transpose() << " heading " << heading;
      saved += pins && a.refined_starts > 1;
    }
  }
  EXPECT_GE(pinned, 8);
  EXPECT_GE(open, 1);
  EXPECT_GE(saved, 1);  // pinned headings that had a second distinct start to skip
}

TEST(AcousticEchoModel, TheHeadingIndexIsTheFirstHypothesisWithinOneDegree) {
  const SensorRig rig = SensorRig::paper_default();
  const double deg = M_PI / 180.0;
  const AcousticEchoModel spread(rig, AcousticTrilaterationOptions{}, EnvironmentMap::from_pool({}));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(spread.heading_index(AcousticTrilaterationOptions{}.heading_hypotheses_deg[k] * deg), k);
  EXPECT_EQ(spread.heading_index(0.6 * deg), 1);
  EXPECT_EQ(spread.heading_index(-44.5 * deg), 2);
  EXPECT_EQ(spread.heading_index((45.0 - 360.0) * deg), 0);  // angles wrap
  EXPECT_EQ(spread.heading_index(10.0 * deg), -1);
  // Two hypotheses half a degree apart: the second's own angle is within 1 deg of the first,
  // and the first wins, as the search defines it (no shortcut by equality).
  AcousticTrilaterationOptions close;
  close.heading_hypotheses_deg = {0.0, 0.5};
  const AcousticEchoModel tight(rig, close, EnvironmentMap::from_pool({}));
  EXPECT_EQ(tight.heading_index(0.5 * deg), 0);
  EXPECT_EQ(tight.heading_index(1.2 * deg), 1);
}

// A pose with a frame post well inside beam 0's cone and no part of the body in it: a beam that
// heard only the background rules it out when posts must echo (the default), not otherwise.
TEST(AcousticTrilateration, ALatestPingThePreviousOnesOutvoteIsNotUsed) {
  Scene scene;
  const Eigen::Vector2d truth(1.05, 1.0);
  std::vector<bool> heard;
  Observation obs = scene.observe(truth, &heard);
  RangeReadings& r = obs.ranges.value();
  const auto beam = static_cast<Eigen::Index>(std::find(heard.begin(), heard.end(), true) - heard.begin());
  ASSERT_LT(beam, r.range_m.size());
  r.previous_range_m = r.range_m.replicate(1, 2);
  r.previous_age_s = Eigen::MatrixXd::Constant(r.range_m.size(), 2, 0.1);
  const Estimate clean = AcousticTrilateration("acoustic", scene.rig, straight_only()).estimate(obs);
  ASSERT_TRUE(clean.valid) << clean.invalid_reason;
  r.range_m[beam] += 0.03;  // one ping 3 cm long in a beam that hears the leader: within the association gate
  const Estimate voted = AcousticTrilateration("acoustic", scene.rig, straight_only()).estimate(obs);
  ASSERT_TRUE(voted.valid) << voted.invalid_reason;
  EXPECT_LT((voted.position_world_m - clean.position_world_m).norm(), 1e-9);
  AcousticTrilaterationOptions latest = straight_only();
  latest.ping_consensus = false;
  const Estimate fooled = AcousticTrilateration("acoustic", scene.rig, latest).estimate(obs);
  ASSERT_TRUE(fooled.valid) << fooled.invalid_reason;
  EXPECT_GT((fooled.position_world_m - clean.position_world_m).norm(), 1e-3);
  // Malformed previous pings are bad input, named.
  r.previous_range_m.conservativeResize(2, 2);
  const Estimate bad = AcousticTrilateration("acoustic", scene.rig, straight_only()).estimate(obs);
  EXPECT_FALSE(bad.valid);
  EXPECT_EQ(bad.reason, InvalidReason::kBadInput);
  EXPECT_NE(bad.invalid_reason.find("previous pings"), std::string::npos) << bad.invalid_reason;
}

TEST(AcousticTrilateration, EchoesMatchingTheBackgroundAreGated) {
  Scene scene;
  const AcousticEchoModel model(scene.rig, disc_options(), EnvironmentMap::from_pool({}));
  RangeReadings r;
  r.range_m = Eigen::Vector4d(3.5, 1.5, 0.05, kNaN);
  r.age_s = Eigen::Vector4d::Zero();
  std::vector<EchoClass> classes;
  ASSERT_FALSE(model.classify(r, classes).has_value());
  EXPECT_EQ(classes[0], EchoClass::kBackground);   // the end wall
  EXPECT_EQ(classes[1], EchoClass::kCandidate);
  EXPECT_EQ(classes[2], EchoClass::kOutOfLimits);  // inside the blind zone
  EXPECT_EQ(classes[3], EchoClass::kNoEcho);
  for (const AcousticBeam& b : model.beams()) EXPECT_NEAR(b.background.nearest_m, 3.5, 0.03);

  // The estimate does not move when a beam that hears the wall hears it a little differently.
  AcousticTrilateration est("acoustic", scene.rig, straight_only());
  const Eigen::Vector2d truth(0.95, 2.0);
  Observation obs = scene.observe(truth);
  ASSERT_NEAR(obs.ranges->range_m[3], 3.5, 1e-9);  // a3 hears the wall
  const Estimate a = est.estimate(obs);
  obs.ranges->range_m[3] = 3.53;
  const Estimate b = est.estimate(obs);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR((a.position_world_m - b.position_world_m).norm(), 0.0, 1e-9);
}

TEST(AcousticTrilateration, ZeroOrOneBeamOnTheLeaderIsInvalid) {
  Scene scene;
  AcousticTrilateration est("acoustic", scene.rig, disc_options());
  Observation obs = scene.observe({1.0, 1.5});
  obs.ranges->range_m = Eigen::Vector4d(3.5, 3.5, 3.5, 3.5);
  Estimate e = est.estimate(obs);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("0 echo"), std::string::npos) << e.invalid_reason;
  obs.ranges->range_m = Eigen::Vector4d(3.5, 1.0, kNaN, 3.5);
  e = est.estimate(obs);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("1 echo"), std::string::npos) << e.invalid_reason;
}

TEST(AcousticTrilateration, BrokenReadingsGiveAnInvalidEstimateWithAReason) {
  Scene scene;
  AcousticTrilateration est("acoustic", scene.rig, disc_options());
  const auto with = [&](Eigen::VectorXd ranges, Eigen::VectorXd ages) {
    Observation obs;
    obs.ranges = RangeReadings{std::move(ranges), std::move(ages)};
    Estimate e;
    EXPECT_NO_THROW(e = est.estimate(obs));
    EXPECT_FALSE(e.valid);
    EXPECT_FALSE(e.invalid_reason.empty());
    return e.invalid_reason;
  };
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(with(Eigen::Vector4d::Constant(kNaN), Eigen::Vector4d::Zero()).find("0 echo"), std::string::npos);
  EXPECT_NE(with(Eigen::Vector4d(1.0, inf, 1.0, 1.0), Eigen::Vector4d::Zero()).find("infinite"), std::string::npos);
  EXPECT_NE(with(Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d::Zero()).find("expected 4"), std::string::npos);
  EXPECT_NE(with(Eigen::VectorXd(), Eigen::VectorXd()).find("expected 4"), std::string::npos);
  EXPECT_NE(with(Eigen::Vector4d(1.0, 1.0, 1.0, 1.0), Eigen::Vector2d::Zero()).find("ages"), std::string::npos);
  EXPECT_NE(with(Eigen::Vector4d(1.0, 1.0, 1.0, 1.0), Eigen::Vector4d(0, -1, 0, 0)).find("age"), std::string::npos);
  // Stale readings are ignored, not used.
  const Eigen::Vector4d old = Eigen::Vector4d::Constant(5.0);
  EXPECT_NE(with(Eigen::Vector4d(1.2, 1.2, 1.2, 1.2), old).find("0 echo"), std::string::npos);
  // No acoustic modality at all.
  const Estimate none = est.estimate(Observation{});
  EXPECT_FALSE(none.valid);
  EXPECT_NE(none.invalid_reason.find("acoustic"), std::string::npos);
}

TEST(AcousticTrilateration, OptionsValidationListsEveryProblemAtOnce) {
  AcousticTrilaterationOptions o;
  o.hull.hull_diameter_m = -1;
  o.heading_hypotheses_deg = {0.0, 400.0};
  o.noise.sigma_floor_m = 0;
  o.loss_scale_sigma = 0;
  o.environment_map.resolution_m = 0;
  o.covariance_range_edges_m = {2.0, 1.0};
  o.starts = 0;
  o.heading_prune_cost = kNaN;
  o.ping_agreement_m = -1;
  o.heading_temperature = 0;
  o.sweep_skip_score = -1;
  o.start_skip_score = kNaN;
  o.function_tolerance = 0;
  o.initial_trust_region_radius = kNaN;
  o.alternative_cone_slack_deg = -1;
  const auto problems = o.validate();
  std::set<std::string> keys;
  for (const auto& p : problems) keys.insert(p.key);
  for (const char* k : {"hull.hull_diameter_m", "heading_hypotheses_deg[1]", "noise.sigma_floor_m", "loss_scale_sigma",
                        "environment_map.resolution_m", "covariance_range_edges_m[1]", "starts", "heading_prune_cost", "ping_agreement_m", "heading_temperature",
                        "sweep_skip_score", "start_skip_score", "function_tolerance", "initial_trust_region_radius",
                        "alternative_cone_slack_deg"})
    EXPECT_EQ(keys.count(k), 1u) << k;
  EXPECT_EQ(problems.size(), 15u);
  EXPECT_TRUE(AcousticTrilaterationOptions{}.validate().empty());
  EXPECT_THROW(AcousticTrilateration("x", SensorRig::paper_default(), o), ConfigError);
}

// Training frames of the test's scene: a straight leader on a grid ahead of the head, each
// range off by a few deterministic millimetres.
class SceneSource : public LabelledSource {
 public:
  explicit SceneSource(const Scene& scene, double truth_heading_rad = 0.0)
      : scene_(scene), truth_heading_rad_(truth_heading_rad) {}
  std::size_t size() const override { return 5 * 6 * 6; }
  void for_each(const Visitor& visit) const override {
    int k = 0;
    for (double x : {0.9, 0.95, 1.0, 1.05, 1.1})
      for (double y : {0.8, 1.2, 1.5, 1.8, 2.5, 2.9})
        for (int frame = 0; frame < 6; ++frame) {
          Observation obs = scene_.observe(Eigen::Vector2d(x, y));
          for (Eigen::Index i = 0; i < obs.ranges->range_m.size(); ++i)
            obs.ranges->range_m[i] += 0.002 * std::sin(1.7 * ++k);
          obs.source = "x" + std::to_string(x) + "y" + std::to_string(y);
          visit(obs, GroundTruth{x, y, truth_heading_rad_, Direction::kStraight});
        }
  }

 private:
  const Scene& scene_;
  double truth_heading_rad_;
};

TEST(AcousticTrilateration, FitCalibratesTheHeadingTemperaturePerRangeBand) {
  Scene scene;
  AcousticTrilaterationOptions o = disc_options();
  o.heading_temperature = 2.0;
  AcousticTrilateration est("acoustic", scene.rig, o);
  const std::size_t bands = o.covariance_range_edges_m.size() + 1;
  ASSERT_EQ(est.calibration().heading_temperature.size(), bands);
  for (double t : est.calibration().heading_temperature) EXPECT_EQ(t, 2.0);  // before fit(): the option
  est.fit(SceneSource(scene));
  const AcousticCalibration& cal = est.calibration();
  ASSERT_GT(cal.echoes_used, 0u);
  ASSERT_EQ(cal.heading_temperature.size(), bands);
  ASSERT_EQ(cal.heading_decisions.size(), bands);
  std::size_t fitted = 0;
  for (std::size_t b = 0; b < bands; ++b) {
    SCOPED_TRACE("band " + std::to_string(b));
    if (cal.heading_decisions[b] < 10) {
      EXPECT_EQ(cal.heading_temperature[b], 2.0);  // too few frames decide: the option stays
      continue;
    }
    ++fitted;
    // A point of the search's log grid (which 2.0 is not), inside its bounds.
    EXPECT_NE(cal.heading_temperature[b], 2.0);
    EXPECT_GE(cal.heading_temperature[b], 0.25 - 1e-12);
    EXPECT_LE(cal.heading_temperature[b], 20.0 + 1e-9);
  }
  EXPECT_GE(fitted, 2u);
  // Without the calibration the option is kept, whatever the training says.
  o.calibrate_heading_temperature = false;
  o.heading_temperature = 3.0;
  AcousticTrilateration fixed("acoustic", scene.rig, o);
  fixed.fit(SceneSource(scene));
  for (double t : fixed.calibration().heading_temperature) EXPECT_EQ(t, 3.0);
}

TEST(AcousticTrilateration, ATurningLeaderDecidesTheTemperatureForTheHeadingItIsPassing) {
  // Hypotheses -45, 0, 45 deg: a leader at 11.5 or 30 deg counts for 0 or 45; one midway (22.5
  // deg) belongs to neither and decides nothing.
  Scene scene;
  const auto decisions = [&](double heading_deg) {
    AcousticTrilateration est("acoustic", scene.rig, disc_options());
    est.fit(SceneSource(scene, heading_deg * M_PI / 180.0));
    std::size_t n = 0;
    for (std::size_t d : est.calibration().heading_decisions) n += d;
    return n;
  };
  EXPECT_GT(decisions(0.0), 20u);
  EXPECT_GT(decisions(11.5), 20u);  // the same frames, labelled off the hypothesis
  EXPECT_GT(decisions(30.0), 0u);
  EXPECT_EQ(decisions(22.5), 0u);
}

TEST(AcousticTrilateration, AHotterHeadingPosteriorIsSofter) {
  Scene scene;
  AcousticTrilaterationOptions cold = disc_options(), hot = disc_options();
  cold.heading_temperature = 0.5;
  hot.heading_temperature = 8.0;
  cold.heading_prune_cost = hot.heading_prune_cost = std::numeric_limits<double>::infinity();
  AcousticTrilateration a("cold", scene.rig, cold), b("hot", scene.rig, hot);
  int softer = 0;
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0.95, 2.0), Eigen::Vector2d(1.05, 1.0), Eigen::Vector2d(0.9, 1.5)}) {
    const Observation obs = scene.observe(truth);
    const Estimate ea = a.estimate(obs), eb = b.estimate(obs);
    ASSERT_TRUE(ea.valid && eb.valid) << truth.transpose();
    const double top_a = *std::max_element(ea.direction_prob.begin(), ea.direction_prob.end());
    const double top_b = *std::max_element(eb.direction_prob.begin(), eb.direction_prob.end());
    EXPECT_LE(top_b, top_a + 1e-12) << truth.transpose();
    softer += top_b < top_a - 1e-6;
  }
  EXPECT_GT(softer, 0);
}

TEST(AcousticTrilateration, RegistryBuildsItFromYamlAndRejectsUnknownKeys) {
  EstimatorRegistry registry;
  register_geometry_estimators(registry);
  ASSERT_TRUE(registry.contains("acoustic_trilateration"));
  const SensorRig rig = SensorRig::paper_default();
  const auto est = registry.create(YAML::Load("{type: acoustic_trilateration, name: ac, loss: huber, hull: {post_along_m: 0.16}}"),
                                   rig, "test.yaml");
  EXPECT_EQ(est->name(), "ac");
  EXPECT_TRUE(est->required() == Modalities(Modality::kAcoustic));
  EXPECT_NE(est->clone(), nullptr);
  EXPECT_THROW(registry.create(YAML::Load("{type: acoustic_trilateration, los: huber}"), rig, "test.yaml"), ConfigError);
}

// A saved calibration (trifuse fit) that does not fit the options' bands and hypotheses or the
// rig's rangers is refused with every problem named.
TEST(AcousticTrilateration, ASavedCalibrationThatDoesNotFitTheOptionsOrTheRigIsRefusedNamingEachKey) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilaterationOptions o;
  AcousticCalibration c;
  c.ranger_bias_m = {0.0, 0.0, 0.0};          // the rig has 4 rangers
  c.aspect_offset_m = {0.0};
  c.covariance_scale = {1.0, 1.0};            // 3 bands
  c.heading_temperature = {2.0, 2.0, -1.0};   // not > 0
  LocalEchoOffset l;
  l.heading_index = 3;                        // 3 hypotheses
  c.local_offsets = {l};
  o.calibration = c;
  try {
    AcousticTrilateration e("acoustic", rig, o);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    for (const char* key : {"calibration.covariance_scale", "calibration.heading_temperature[2]",
                            "calibration.local_offsets[0].heading_index", "calibration.ranger_bias_m"})
      EXPECT_NE(w.find(key), std::string::npos) << key << " in " << w;
  }
  c.ranger_bias_m.assign(4, 0.001);
  c.covariance_scale = {1.0, 2.0, 3.0};
  c.heading_temperature = {2.0, 2.0, 2.0};
  c.local_offsets.clear();
  o.calibration = c;
  const AcousticTrilateration e("acoustic", rig, o);
  EXPECT_EQ(e.calibration().covariance_scale, c.covariance_scale);
  EXPECT_EQ(e.calibration().ranger_bias_m, c.ranger_bias_m);
  const YAML::Node saved = e.fitted_config("");
  EXPECT_EQ(saved["calibrate"].as<bool>(), false);
  EXPECT_EQ(saved["calibration"]["covariance_scale"][2].as<double>(), 3.0);
}

}  // namespace
}  // namespace trifuse::geometry
