// Acceptance tests of the ranger model: coverage of the grid against the rig-geometry
// prediction, range noise growing with range, sound-speed bias, device effects, determinism,
// validation.
#include "trifuse/sim/ranger_model.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
const double kGridX[] = {0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6};
const double kGridY[] = {0.7, 0.9, 1.7, 1.9, 2.9, 3.1};
// The body (hull, thrusters, propellers) seen end-on, as a disc: its half-width is half the
// thruster spacing plus a propeller radius (7.25 cm with the defaults; the design note's 8 cm
// was for 0.14 m spacing with a smaller hull overhang).
const double kDiscRadius = 0.5 * (TargetGeometry{}.thruster_spacing_m + TargetGeometry{}.propeller_diameter_m);

Scene scene_at(double x, double y, double heading_rad = 0.0) {
  TargetPose pose;
  pose.x_m = x;
  pose.y_m = y;
  pose.heading_rad = heading_rad;
  return Scene(PoolGeometry{}, TargetGeometry{}, pose);
}

// The design note's rig-geometry prediction, computed independently of the model: a beam sees
// the target when the angle between its axis and the direction to the target centre, less the
// angular radius atan(r / d) of the body's disc (kDiscRadius), is within the detection half-angle.
int beams_predicted(const SensorRig& rig, const Eigen::Vector3d& centre, std::vector<bool>* which = nullptr,
                    std::vector<double>* margin_deg = nullptr) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  int n = 0;
  for (const Ranger& r : rig.rangers) {
    const Eigen::Vector3d o = T * r.position_head_m;
    const Eigen::Vector3d a = T.linear() * r.axis_head();
    const Eigen::Vector3d to = centre - o;
    const double d = to.norm();
    const double angle = std::acos(std::clamp(a.dot(to) / d, -1.0, 1.0));
    const bool sees = angle - std::atan(kDiscRadius / d) <= r.half_angle_deg * kDeg;
    if (which) which->push_back(sees);
    if (margin_deg) margin_deg->push_back((angle - std::atan(kDiscRadius / d)) / kDeg - r.half_angle_deg);
    n += sees;
  }
  return n;
}

TEST(RangerModel, GridCoverageMatchesRigGeometry) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticSimOptions opt;
  RangerModel model(opt, Water::pool(), rig.rangers);
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  Rng rng(5);
  double worst_margin = 0;
  int hull_2_to_4 = 0, hull_none = 0, frame_only = 0, exact = 0, off_by_one = 0, worse = 0, in_2_to_4 = 0, in_none = 0, model_2_to_4 = 0, model_none = 0;
  std::string table;
  double t = 0;
  for (double y : kGridY) {
    for (double x : kGridX) {
      const Scene scene = scene_at(x, y);
      std::vector<bool> which;
      std::vector<double> margin;
      const int predicted = beams_predicted(rig, scene.pose().origin(), &which, &margin);
      const int predicted_hull = beams_predicted(rig, scene.pose().origin() + scene.pose().forward() * 0.16);
      hull_2_to_4 += predicted_hull >= 2;
      hull_none += predicted_hull == 0;
      int seen = 0;
      for (int i = 0; i < 4; ++i) {
        PingTruth truth;
        model.ping(scene, T, i, t, rng, &truth);
        t += 0.025;
        // The disc stands for the hull, thrusters and propellers: a beam sees it when they carry
        // a tenth of the detected echo. Echoes of the frame alone (its posts stand 15 cm to
        // either side) are counted apart.
        const bool body = truth.body_fraction >= 0.1;
        const bool sees = truth.echo == EchoSource::kTarget && body;
        seen += sees;
        if (sees != which[static_cast<std::size_t>(i)]) {
          worst_margin = std::max(worst_margin, std::abs(margin[static_cast<std::size_t>(i)]));
          std::printf("  x=%.1f y=%.1f beam %d: model %d, prediction %d, %.1f deg from the predicted cone's edge\n", x, y, i,
                      sees, static_cast<int>(which[static_cast<std::size_t>(i)]), margin[static_cast<std::size_t>(i)]);
        }
        frame_only += truth.echo == EchoSource::kTarget && !body;
      }
      const int diff = std::abs(seen - predicted);
      exact += diff == 0;
      off_by_one += diff == 1;
      worse += diff > 1;
      in_2_to_4 += predicted >= 2;
      in_none += predicted == 0;
      model_2_to_4 += seen >= 2;
      model_none += seen == 0;
      char buf[32];
      std::snprintf(buf, sizeof buf, " %d/%d", seen, predicted);
      table += buf;
    }
    table += "\n";
  }
  std::printf("beams seeing the target, model/prediction (rows y = 0.7 .. 3.1, columns x = 0.4 .. 1.6):\n%s",
              table.c_str());
  std::printf("exact %d, off by one %d, worse %d; predicted in 2-4 beams %d, in none %d; model in 2-4 %d, none %d\n",
              exact, off_by_one, worse, in_2_to_4, in_none, model_2_to_4, model_none);
  std::printf("beams whose first echo is the frame: %d; prediction about the hull's middle: 2-4 %d, none %d\n", frame_only,
              hull_2_to_4, hull_none);
  // The disc is an approximation of the body, and the model's cone edge is soft (beam pattern
  // and threshold): a body that only grazes the cone echoes too weakly. Every location matches
  // except where a beam sits within 1 deg of the predicted cone's edge (2 of 42 with the
  // defaults, both 0.5 deg inside).
  EXPECT_GE(exact, 40);
  EXPECT_EQ(worse, 0);
  EXPECT_LE(worst_margin, 1.0);
  // The rig geometry itself (no model involved): 32 locations in 2-4 beams, 6 in none.
  EXPECT_EQ(in_2_to_4, 32);
  EXPECT_EQ(in_none, 6);
  EXPECT_EQ(std::abs(model_none - in_none) + std::abs(model_2_to_4 - in_2_to_4) <= 4, true);
}

// Repeated pings on the target straight ahead: the spread of the readings grows with range
// (sigma = 3 mm + 0.1 % of range), the mean is the geometric range.
struct Spread {
  double mean_m, sd_m;
  int target_echoes;
};
Spread repeated(double y, const AcousticSimOptions& opt, const Water& water, int n = 400) {
  const SensorRig rig = SensorRig::paper_default();
  RangerModel model(opt, water, rig.rangers);
  const Scene scene = scene_at(1.0, y);
  Rng rng(17);
  double s = 0, s2 = 0;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    PingTruth truth;
    const double r = model.ping(scene, rig.T_world_head_iso(), 1, 0.1 * i, rng, &truth);
    if (truth.source != EchoSource::kTarget) continue;  // outliers, dropouts, ghosts apart
    s += r;
    s2 += r * r;
    ++k;
  }
  const double mean = s / k;
  return {mean, std::sqrt(std::max(0.0, s2 / k - mean * mean)), k};
}

TEST(RangerModel, RangeNoiseGrowsWithRange) {
  const Spread near = repeated(0.9, AcousticSimOptions{}, Water::pool());
  const Spread far = repeated(2.9, AcousticSimOptions{}, Water::pool());
  std::printf("straight ahead, ranger a1: y=0.9 mean %.4f m sd %.2f mm (%d echoes) | y=2.9 mean %.4f m sd %.2f mm (%d)\n",
              near.mean_m, 1e3 * near.sd_m, near.target_echoes, far.mean_m, 1e3 * far.sd_m, far.target_echoes);
  EXPECT_GT(near.target_echoes, 350);
  EXPECT_GT(far.target_echoes, 350);
  // sigma = 3 mm + 0.1 % of range: 3.4 mm at 0.4 m, 5.4 mm at 2.4 m.
  EXPECT_NEAR(near.sd_m, 0.0034, 0.0006);
  EXPECT_NEAR(far.sd_m, 0.0054, 0.0008);
  EXPECT_GT(far.sd_m, 1.3 * near.sd_m);
  // The nearest target surface in the beam: the propeller plane is 0.40 / 2.40 m ahead of the
  // head; the transducer sits 7 cm lower and 3 cm aside.
  EXPECT_NEAR(near.mean_m, 0.40, 0.02);
  EXPECT_NEAR(far.mean_m, 2.40, 0.02);
}

TEST(RangerModel, ColdRiverWaterBiasesTheRange) {
  // 15 C water: 1467.2 m/s, the device assumes 1482: readings 1.0101 times too long.
  Water cold = Water::pool();
  cold.temperature_c = 15.0;
  AcousticSimOptions quiet;
  quiet.noise_sigma_m = quiet.noise_sigma_per_m = 0;
  const Spread warm = repeated(2.9, quiet, Water::pool(), 50);
  const Spread c = repeated(2.9, quiet, cold, 50);
  EXPECT_NEAR(c.mean_m / warm.mean_m, 1482.0 / cold.sound_speed_mps(), 1e-9);
  EXPECT_NEAR(c.mean_m - warm.mean_m, 0.0242, 0.002);
}

TEST(RangerModel, DeviceEffectsHaveTheirRates) {
  const SensorRig rig = SensorRig::paper_default();
  const Scene scene = scene_at(1.0, 1.9);
  for (DropoutReading mode : {DropoutReading::kNan, DropoutReading::kMaxRange, DropoutReading::kHold}) {
    AcousticSimOptions opt = AcousticSimOptions::river();
    opt.dropout_reading = mode;
    RangerModel model(opt, Water::river(), rig.rangers);
    Rng rng(23);
    int drop = 0, out = 0, ghost = 0, n = 2000;
    for (int i = 0; i < n; ++i) {
      PingTruth t;
      const double r = model.ping(scene, rig.T_world_head_iso(), i % 4, 0.025 * i, rng, &t);
      drop += t.source == EchoSource::kDropout;
      out += t.source == EchoSource::kOutlier;
      ghost += t.source == EchoSource::kGhost;
      if (t.source == EchoSource::kDropout) {
        if (mode == DropoutReading::kNan) {
          EXPECT_TRUE(std::isnan(r));
        } else if (mode == DropoutReading::kMaxRange) {
          EXPECT_EQ(r, rig.rangers[0].max_range_m);
        } else if (i >= 40) {
          EXPECT_TRUE(std::isfinite(r));  // holds the last reading
        }
      }
      if (t.source == EchoSource::kOutlier) {
        EXPECT_GE(r, rig.rangers[0].min_range_m);
        EXPECT_LE(r, rig.rangers[0].max_range_m);
      }
    }
    // River: 10 % dropouts, 10 % outliers, 1 % ghosts (binomial sd about 0.5 %).
    EXPECT_NEAR(drop / static_cast<double>(n), 0.10, 0.02);
    EXPECT_NEAR(out / static_cast<double>(n), 0.10, 0.02);
    EXPECT_NEAR(ghost / static_cast<double>(n), 0.01, 0.006);
  }
}

TEST(RangerModel, EmptyPoolEchoesFromTheEndWall) {
  // Target far to the side, out of every beam: the beams hear the end wall 3.5 m ahead.
  const SensorRig rig = SensorRig::paper_default();
  RangerModel model(AcousticSimOptions{}, Water::pool(), rig.rangers);
  const Scene scene = scene_at(0.2, 0.6);
  for (int i = 1; i < 3; ++i) {
    const PingTruth t = model.echo(scene, rig.T_world_head_iso(), i);
    EXPECT_EQ(t.echo, EchoSource::kEndWall) << i;
    EXPECT_NEAR(t.true_range_m, 3.5, 0.05);
  }
}

TEST(RangerModel, DeterministicPerSeed) {
  const SensorRig rig = SensorRig::paper_default();
  const Scene scene = scene_at(0.8, 1.7, M_PI / 4);
  const auto run = [&](std::uint64_t seed) {
    RangerModel model(AcousticSimOptions{}, Water::pool(), rig.rangers);
    Rng rng = Rng::stream(seed, 3, Stream::kAcoustic);
    std::vector<double> out;
    for (int i = 0; i < 200; ++i) out.push_back(model.ping(scene, rig.T_world_head_iso(), i % 4, 0.025 * i, rng));
    return out;
  };
  const auto a = run(1), b = run(1), c = run(2);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])));
    differ += !(a[i] == c[i] || (std::isnan(a[i]) && std::isnan(c[i])));
  }
  EXPECT_GT(differ, 150);
}

TEST(RangerModel, ValidateReportsEveryBadField) {
  AcousticSimOptions o;
  o.rays_target = 0;
  o.beam_width_3db_deg = -1;
  o.echo_threshold_db = 3;
  o.target_reflectivity = 1.5;
  o.assumed_sound_speed_mps = 340;
  const auto problems = o.validate();
  std::set<std::string> keys;
  for (const auto& p : problems) keys.insert(p.key);
  EXPECT_EQ(keys, (std::set<std::string>{"rays_target", "beam_width_3db_deg", "echo_threshold_db", "target_reflectivity",
                                         "assumed_sound_speed_mps"}));
  EXPECT_EQ(problems.size(), 5u);
  EXPECT_TRUE(AcousticSimOptions{}.validate().empty());
  EXPECT_TRUE(AcousticSimOptions::river().validate().empty());
}

}  // namespace
}  // namespace trifuse::sim
