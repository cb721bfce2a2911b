// Acceptance tests of the wake and pressure-array models: near wake well above the still-water
// noise, far wake indistinguishable from it (out of the jet physics, no cut-off), L/R mirror
// symmetry, determinism, validation.
#include "trifuse/sim/pressure_array_model.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "trifuse/core/direction.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {
namespace {

double heading_of(Direction d) { return d == Direction::kLeft ? M_PI / 4 : d == Direction::kRight ? -M_PI / 4 : 0.0; }

struct CaseResult {
  double rms_still_pa = 0;  // RMS over ports and still samples of p - still mean
  double rms_run_pa = 0;    // RMS over ports and run samples of p - still mean
  Eigen::VectorXd mean_rel_pa;  // per port, run mean minus still mean
  std::vector<Eigen::VectorXd> samples;
};

CaseResult simulate(double x, double y, Direction d, std::uint64_t seed, const Water& water = Water::pool(),
                    double still_s = 30.0, double run_s = 30.0) {
  const SensorRig rig = SensorRig::paper_default();
  TargetPose pose;
  pose.x_m = x;
  pose.y_m = y;
  pose.heading_rad = heading_of(d);
  const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
  Rng rng = Rng::stream(seed, 0, Stream::kPressure);
  PressureArrayModel model(PressureSimOptions{}, WakeOptions{}, water, rig, rng);
  const auto on = Propulsion{}.thrusters(d);
  const std::array<ThrusterState, 2> off{};
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  const int n_still = static_cast<int>(std::lround(still_s / 0.1));
  const int n_run = static_cast<int>(std::lround(run_s / 0.1));
  CaseResult r;
  for (int k = 0; k < n_still + n_run; ++k)
    r.samples.push_back(model.sample(scene, T, k < n_still ? off : on, 0.1 * k, rng));
  const Eigen::Index np = r.samples[0].size();
  Eigen::VectorXd still_mean = Eigen::VectorXd::Zero(np), run_mean = Eigen::VectorXd::Zero(np);
  for (int k = 0; k < n_still; ++k) still_mean += r.samples[static_cast<std::size_t>(k)] / n_still;
  for (int k = n_still; k < n_still + n_run; ++k) run_mean += r.samples[static_cast<std::size_t>(k)] / n_run;
  double ss = 0, sr = 0;
  for (int k = 0; k < n_still + n_run; ++k) {
    const double e2 = (r.samples[static_cast<std::size_t>(k)] - still_mean).squaredNorm();
    (k < n_still ? ss : sr) += e2;
  }
  r.rms_still_pa = std::sqrt(ss / (n_still * np));
  r.rms_run_pa = std::sqrt(sr / (n_run * np));
  r.mean_rel_pa = run_mean - still_mean;
  return r;
}

TEST(PressureArrayModel, NearWakeIsFarAboveStillWaterNoise) {
  const CaseResult r = simulate(1.0, 0.7, Direction::kStraight, 11);
  std::printf("near wake x=1.0 y=0.7 S: rms run %.1f Pa, still %.2f Pa, ratio %.1f\n", r.rms_run_pa, r.rms_still_pa,
              r.rms_run_pa / r.rms_still_pa);
  EXPECT_GT(r.rms_still_pa, 2.0);  // the sensor noise is there
  EXPECT_LT(r.rms_still_pa, 6.0);
  EXPECT_GE(r.rms_run_pa, 10.0 * r.rms_still_pa);
}

TEST(PressureArrayModel, FarWakeIsLostInTheNoise) {
  // No range cut-off exists in the model: the decay comes from the jet's 1/x velocity law and its
  // growing width. Every x and direction at y = 1.7, a few at 1.9 and 2.9.
  std::vector<std::pair<double, double>> where;
  for (double x : {0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6}) where.push_back({x, 1.7});
  for (double x : {0.8, 1.0, 1.2}) where.push_back({x, 1.9});
  for (double x : {1.0}) where.push_back({x, 2.9});
  double worst = 0;
  std::uint64_t seed = 100;
  for (const auto& [x, y] : where)
    for (Direction d : {Direction::kLeft, Direction::kStraight, Direction::kRight}) {
      const CaseResult r = simulate(x, y, d, seed++);
      const double ratio = r.rms_run_pa / r.rms_still_pa;
      worst = std::max(worst, ratio);
      EXPECT_LE(ratio, 2.0) << "x=" << x << " y=" << y << " " << to_code(d) << " run " << r.rms_run_pa << " still "
                            << r.rms_still_pa;
    }
  std::printf("far wake: worst rms ratio %.2f\n", worst);
}

// Mirror symmetry: the pool, the head and the target are symmetric about x = 1.0, and L and R
// are mirror images (the thrusters swap roles), so port (row, col) under L at x reads what port
// (row, 2 - col) reads under R at 2 - x. Means over 8 seeds, compared within 4 standard errors
// (measured from the seed-to-seed spread). At x = 1.0 the forward jet passes the ports about
// 20 cm to the side (45 deg heading) and both patterns are within the noise; at x = 0.8 / 1.2,
// y = 0.7 the jet reaches the outer column and each pattern is clearly one-sided.
struct MeanPattern {
  Eigen::VectorXd mean, se;
};
MeanPattern mean_pattern(double x, double y, Direction d, std::uint64_t seed0, int seeds = 8) {
  std::vector<Eigen::VectorXd> runs;
  for (int k = 0; k < seeds; ++k) runs.push_back(simulate(x, y, d, seed0 + static_cast<std::uint64_t>(k)).mean_rel_pa);
  MeanPattern m;
  m.mean = Eigen::VectorXd::Zero(9);
  for (const auto& r : runs) m.mean += r / seeds;
  Eigen::VectorXd var = Eigen::VectorXd::Zero(9);
  for (const auto& r : runs) var += (r - m.mean).cwiseAbs2() / (seeds - 1);
  m.se = (var / seeds).cwiseSqrt();
  return m;
}

TEST(PressureArrayModel, LeftAndRightGiveMirrorImagePatterns) {
  for (double y : {0.7, 0.9})
    for (double x : {0.8, 1.0}) {
      const MeanPattern l = mean_pattern(x, y, Direction::kLeft, 1000);
      const MeanPattern r = mean_pattern(2.0 - x, y, Direction::kRight, 2000);
      double worst = 0, one_sided_l = 0, one_sided_r = 0;
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
          const int a = row * 3 + col, b = row * 3 + (2 - col);
          const double se = std::hypot(l.se[a], r.se[b]);
          worst = std::max(worst, std::abs(l.mean[a] - r.mean[b]) / se);
          EXPECT_LT(std::abs(l.mean[a] - r.mean[b]), 4.0 * se + 0.5)
              << "y=" << y << " x=" << x << " port (" << row << "," << col << "): L " << l.mean[a] << " R " << r.mean[b];
        }
        // One-sidedness of each pattern in standard errors of the difference.
        one_sided_l = std::max(one_sided_l, (l.mean[row * 3 + 2] - l.mean[row * 3]) / std::hypot(l.se[row * 3 + 2], l.se[row * 3]));
        one_sided_r = std::max(one_sided_r, (r.mean[row * 3] - r.mean[row * 3 + 2]) / std::hypot(r.se[row * 3], r.se[row * 3 + 2]));
      }
      std::printf("mirror y=%.1f: L at x=%.1f mid row %.1f %.1f %.1f | R at x=%.1f mid row %.1f %.1f %.1f Pa; worst mismatch "
                  "%.1f se; one-sided L %.1f se, R %.1f se\n",
                  y, x, l.mean[3], l.mean[4], l.mean[5], 2.0 - x, r.mean[3], r.mean[4], r.mean[5], worst, one_sided_l,
                  one_sided_r);
      if (y == 0.7 && x == 0.8) {
        EXPECT_GT(one_sided_l, 5.0);
        EXPECT_GT(one_sided_r, 5.0);
      }
    }
}

TEST(PressureArrayModel, RowsDifferByTheirHydrostaticHead) {
  const SensorRig rig = SensorRig::paper_default();
  const Scene scene(PoolGeometry{}, TargetGeometry{}, TargetPose{});
  PressureSimOptions opt;
  opt.offset_sd_pa = 0.0;
  Rng rng(3);
  PressureArrayModel model(opt, WakeOptions{}, Water::pool(), rig, rng);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(9);
  for (int k = 0; k < 300; ++k) mean += model.sample(scene, rig.T_world_head_iso(), {}, 0.1 * k, rng) / 300.0;
  // rho g 30 mm = 998 * 9.81 * 0.03 = 293.7 Pa per row; the top row is shallowest.
  for (int col = 0; col < 3; ++col) {
    EXPECT_NEAR(mean[3 + col] - mean[col], 293.7, 4.0);
    EXPECT_NEAR(mean[6 + col] - mean[3 + col], 293.7, 4.0);
  }
  // Absolute level: atmosphere plus 0.25 m of water at the middle row.
  EXPECT_NEAR(mean[4], 101325.0 + 998 * 9.81 * 0.25, 4.0);
}

TEST(PressureArrayModel, RiverHeadHeaveIsARealSignal) {
  const SensorRig rig = SensorRig::paper_default();
  const Scene scene(PoolGeometry{}, TargetGeometry{}, TargetPose{});
  Water w = Water::river();
  w.current_mps = 0.0;  // heave alone
  // The heave arrives as the head's pose (HeadMotion, the one model every sensor sees); the
  // model adds none of its own, so a head held still reads still water even in the river.
  for (bool heaving : {false, true}) {
    Rng rng(4);
    PressureArrayModel model(PressureSimOptions{}, WakeOptions{}, w, rig, rng);
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 100; ++k) {
      const double t = 0.1 * k;
      Eigen::Isometry3d T = rig.T_world_head_iso();
      if (heaving) T.translation().z() += w.head_heave_amplitude_m * std::sin(2 * M_PI * t / w.head_heave_period_s);
      const double p = model.sample(scene, T, {}, t, rng)[4];
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
    if (heaving) {
      // +-10 mm of heave: about +-98 Pa.
      EXPECT_GT(hi - lo, 150.0);
      EXPECT_LT(hi - lo, 240.0);
    } else {
      // White noise 2.8 Pa and a 2 Pa drift: a 10 s peak-to-peak well under 40 Pa.
      EXPECT_LT(hi - lo, 40.0);
    }
  }
}

// The river current loads the port facing it (port 4, facing +y, into the -y current) with its
// stagnation pressure 0.5 rho U^2 = 0.5 * 998 * 0.3^2 = 44.9 Pa, at all times (still water
// too). Two runs of one seed, with and without the current, draw the same offsets, drift,
// noise and turbulence, so their difference is the current's load alone.
TEST(PressureArrayModel, RiverCurrentAddsItsStagnationLoad) {
  Water w = Water::river();
  w.head_heave_amplitude_m = 0.0;
  Water calm = w;
  calm.current_mps = 0.0;
  calm.current_turbulence = 0.0;
  const double q = 0.5 * 998 * 0.3 * 0.3;  // 44.9 Pa
  {
    // A steady current: every still-water sample differs by q, up to the 1 Pa output step of
    // each run.
    Water steady = w;
    steady.current_turbulence = 0.0;
    const CaseResult r = simulate(1.0, 2.9, Direction::kStraight, 31, steady, 10.0, 10.0);
    const CaseResult c = simulate(1.0, 2.9, Direction::kStraight, 31, calm, 10.0, 10.0);
    for (int k = 0; k < 100; ++k) {
      const double d = r.samples[static_cast<std::size_t>(k)][4] - c.samples[static_cast<std::size_t>(k)][4];
      EXPECT_NEAR(d, q, 1.0) << k;
    }
  }
  // A turbulent current (intensity 0.1): the port sees 0.5 rho (U + u')^2, q (1 + 0.1^2) on
  // average; the 10 s mean of the fluctuation's cross term 2 U u' keeps it within 5 Pa.
  const CaseResult r = simulate(1.0, 2.9, Direction::kStraight, 31, w, 10.0, 10.0);
  const CaseResult c = simulate(1.0, 2.9, Direction::kStraight, 31, calm, 10.0, 10.0);
  double diff = 0;
  for (int k = 0; k < 100; ++k) diff += (r.samples[static_cast<std::size_t>(k)][4] - c.samples[static_cast<std::size_t>(k)][4]) / 100.0;
  EXPECT_NEAR(diff, q * (1 + 0.1 * 0.1), 5.0);
}

TEST(PressureArrayModel, DeterministicPerSeed) {
  const CaseResult a = simulate(1.0, 0.7, Direction::kStraight, 77, Water::pool(), 5.0, 5.0);
  const CaseResult b = simulate(1.0, 0.7, Direction::kStraight, 77, Water::pool(), 5.0, 5.0);
  const CaseResult c = simulate(1.0, 0.7, Direction::kStraight, 78, Water::pool(), 5.0, 5.0);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  int differ = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k], b.samples[k]);
    differ += a.samples[k] != c.samples[k];
  }
  EXPECT_GT(differ, static_cast<int>(a.samples.size()) * 9 / 10);
}

// One source of the sampling rate: at a 20 Hz rig the drift keeps its 5 s correlation time
// (it stepped with a separate 0.1 s period before, which halved it at 20 Hz).
TEST(PressureArrayModel, DriftCorrelationTimeFollowsTheRigRate) {
  SensorRig rig = SensorRig::paper_default();
  rig.pressure_rate_hz = 20.0;
  PressureSimOptions o;
  o.white_noise_pa = 0.0;
  o.quantization_pa = 1e-6;
  o.offset_sd_pa = 0.0;
  const Scene scene(PoolGeometry{}, TargetGeometry{}, TargetPose{});
  Rng rng = Rng::stream(3, 0, Stream::kPressure);
  PressureArrayModel model(o, WakeOptions{}, Water::pool(), rig, rng);
  EXPECT_DOUBLE_EQ(model.sample_period_s(), 0.05);
  const std::array<ThrusterState, 2> off{};
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  std::vector<double> x;
  const int n = 20 * 4000;  // 4000 s: 800 correlation times
  for (int k = 0; k < n; ++k) x.push_back(model.sample(scene, T, off, 0.05 * k, rng)[0]);
  double mean = 0;
  for (double v : x) mean += v / n;
  const int lag = 100;  // 5 s at 20 Hz
  double c0 = 0, c1 = 0;
  for (int k = 0; k + lag < n; ++k) {
    c0 += (x[k] - mean) * (x[k] - mean);
    c1 += (x[k] - mean) * (x[k + lag] - mean);
  }
  // exp(-1) = 0.37 at one correlation time; a 2.5 s process would give exp(-2) = 0.14.
  EXPECT_NEAR(c1 / c0, std::exp(-1.0), 0.08);
}

TEST(PressureArrayModel, ValidateReportsEveryBadField) {
  PressureSimOptions p;
  p.offset_sd_pa = -1;
  p.white_noise_pa = -1;
  p.drift_tau_s = -5;
  p.turbulence_port_correlation = 2;
  const auto problems = p.validate();
  EXPECT_EQ(problems.size(), 4u);
  std::set<std::string> keys;
  for (const auto& q : problems) keys.insert(q.key);
  EXPECT_EQ(keys, (std::set<std::string>{"offset_sd_pa", "white_noise_pa", "drift_tau_s", "turbulence_port_correlation"}));
  EXPECT_TRUE(PressureSimOptions{}.validate().empty());
}

}  // namespace
}  // namespace trifuse::sim
