// The simulator end to end: configs, determinism, faults, moving leaders, the CLI.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "trifuse/core/config.hpp"
#include "trifuse/data/dataset_check.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/sim/simulator.hpp"

namespace trifuse::sim {
namespace {

namespace fs = std::filesystem;

const std::string kConfigs = std::string(TRIFUSE_SOURCE_DIR) + "/configs/sim/";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trifuse_sim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// A small but complete run: 3 cases, 3 frames at 96x72.
SimConfig small_config(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"cases.only=[x100_y070_S, x060_y190_L, x140_y290_R]", "timeline.frames_per_case=3",
                                "timeline.still_water_s=5", "timeline.camera_start_after_run_s=2",
                                "camera.width_px=96", "camera.height_px=72"};
  o.insert(o.end(), extra.begin(), extra.end());
  return SimConfig::load(kConfigs + "quick.yaml", o);
}

void write_dataset(const SimConfig& config, const fs::path& dir, int threads) {
  eval::simulate_dataset(Simulator(config), dir.string(), {false, threads});
}

std::map<std::string, std::string> read_tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return files;
}

TEST(SimConfig, ShippedConfigsLoadAndPlanTheirCases) {
  EXPECT_EQ(Simulator(SimConfig::load(kConfigs + "quick.yaml")).cases().size(), 126u);
  EXPECT_EQ(Simulator(SimConfig::load(kConfigs + "paper.yaml")).cases().size(), 126u);
  EXPECT_EQ(SimConfig::load(kConfigs + "paper.yaml").timeline.frames_per_case, 800);
  EXPECT_EQ(Simulator(SimConfig::load(kConfigs + "field.yaml")).cases().size(), 18u);
  EXPECT_EQ(SimConfig::load(kConfigs + "field.yaml").water.name, "river");
  EXPECT_EQ(SimConfig::load(kConfigs + "field.yaml").acoustic.outlier_probability,
            AcousticSimOptions::river().outlier_probability);
  EXPECT_EQ(Simulator(SimConfig::load(kConfigs + "offgrid.yaml")).cases().size(), 126u);
  EXPECT_EQ(SimConfig::load(kConfigs + "faults.yaml").faults.size(), 5u);
  EXPECT_EQ(SimConfig::load(kConfigs + "trajectory.yaml").variant, Variant::kTrajectory);
}

TEST(SimConfig, RejectsUnknownKeysAndBadValuesWithTheirPath) {
  try {
    SimConfig::load(kConfigs + "quick.yaml", {"camera.widht_px=3", "timeline.frames_per_case=-1", "seed=abc"});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("camera.widht_px: unknown key"), std::string::npos) << w;
    EXPECT_NE(w.find("seed: expected a non-negative integer"), std::string::npos) << w;
  }
  try {
    SimConfig::load(kConfigs + "quick.yaml", {"timeline.frames_per_case=-1", "water.preset=pool", "faults=[{kind: dead_ranger, sensor: 9}]"});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("timeline.frames_per_case: must be > 0"), std::string::npos) << w;
    EXPECT_NE(w.find("faults[0].sensor: no such ranger"), std::string::npos) << w;
  }
  EXPECT_THROW(SimConfig::load(kConfigs + "quick.yaml", {"water.preset=ocean"}), ConfigError);
  EXPECT_THROW(SimConfig::load(kConfigs + "quick.yaml", {"acoustic.preset=lake"}), ConfigError);
  const SimConfig river = SimConfig::load(kConfigs + "quick.yaml", {"water.preset=river", "water.temperature_c=8"});
  EXPECT_EQ(river.water.name, "river");
  EXPECT_EQ(river.water.temperature_c, 8.0);
  EXPECT_GT(river.water.beta_d_per_m.x(), 2.0);
}

// One JPEG quality: output.jpeg_quality, the one the writer applies; camera.jpeg_quality is gone.
TEST(SimConfig, OneJpegQuality) {
  try {
    SimConfig::load(kConfigs + "quick.yaml", {"camera.jpeg_quality=50"});
    FAIL() << "camera.jpeg_quality was validated but never read; it must not be accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.jpeg_quality: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_EQ(SimConfig::load(kConfigs + "quick.yaml", {"output.jpeg_quality=50"}).output.jpeg_quality, 50);
}

// One head heave and one vibration model (docs/simulator/head-motion.md): the pressure model's
// own heave (phase 0, against the head's drawn phase: switched on, the ports saw a second heave
// the camera and rangers did not) and the camera's own per-frame target vibration (which no
// other sensor saw) are gone, and their keys with them.
TEST(SimConfig, OneHeadHeaveAndOneVibration) {
  const std::pair<std::string, std::string> settings[] = {{"pressure.apply_head_heave", "true"},
                                                          {"camera.vibration_amplitude_m", "0.003"}};
  for (const auto& [key, value] : settings) {
    try {
      SimConfig::load(kConfigs + "quick.yaml", {key + "=" + value});
      FAIL() << key << " was a second model of the head's heave or of the leader's vibration; it must not be accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key + ": unknown key"), std::string::npos) << e.what();
    }
  }
}

// Every ranger pings in one cycle: a ranger whose rate differs is rejected, not silently ignored.
TEST(SimConfig, RejectsRangersWithDifferentRates) {
  try {
    SimConfig::load(kConfigs + "quick.yaml", {"rig.rangers[2].rate_hz=5"});
    FAIL() << "a 5 Hz ranger among 10 Hz ones must be rejected";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.rangers[2].rate_hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one cycle"), std::string::npos) << e.what();
  }
  const SimConfig all5 = SimConfig::load(kConfigs + "quick.yaml", {"rig.rangers=[{name: a0, rate_hz: 5}, {name: a1, rate_hz: 5}]"});
  EXPECT_EQ(all5.rig.rangers.size(), 2u);
}

TEST(Simulator, SameSeedSameBytesAnyThreadCountOtherSeedOtherBytes) {
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b"), c = temp_dir("det_c");
  write_dataset(small_config(), a, 1);
  write_dataset(small_config(), b, 2);
  write_dataset(small_config({"seed=8"}), c, 2);
  const auto ta = read_tree(a), tb = read_tree(b), tc = read_tree(c);
  ASSERT_GT(ta.size(), 10u);
  EXPECT_EQ(ta, tb);
  ASSERT_EQ(ta.size(), tc.size());
  // Every image, ranger and pressure file differs; only what does not depend on a draw (the
  // case headers and the frame index: times and file names) agrees.
  for (const auto& [name, bytes] : ta) {
    const bool seedless = name.find("case.yaml") != std::string::npos || name.find("frames.csv") != std::string::npos;
    if (seedless)
      EXPECT_EQ(tc.at(name), bytes) << name;
    else
      EXPECT_NE(tc.at(name), bytes) << name;
  }
  EXPECT_TRUE(data::check_dataset(a.string()).empty());
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

// configs/sim/faults.yaml's five faults, each where its window says and nowhere else. The case
// runs 0 to 72.5 s: still water to 30 s, frames every 0.25 s from 62 s to 71.75 s, a 0.5 s tail.
TEST(Simulator, FaultsShowInTheData) {
  const fs::path dir = temp_dir("faults");
  SimConfig config = SimConfig::load(kConfigs + "faults.yaml",
                                     {"cases.only=[x100_y090_S]", "timeline.frames_per_case=40", "camera.width_px=64",
                                      "camera.height_px=48"});
  write_dataset(config, dir, 1);
  const data::DatasetReader reader(dir.string());
  const data::CaseReader cr = reader.open_case("x100_y090_S");
  // Dead ranger 1 from 66 s: it heard the target before, and every one of its pings after is NaN,
  // while its mirror image, ranger 2, goes on hearing it.
  int before = 0, after = 0, after_finite = 0, mirror_after_finite = 0;
  for (const auto& row : cr.acoustic()) {
    if (row.sensor == 2 && row.t_s >= 66 && std::isfinite(row.range_m)) ++mirror_after_finite;
    if (row.sensor != 1) continue;
    if (row.t_s < 66 && std::isfinite(row.range_m)) ++before;
    if (row.t_s >= 66) {
      ++after;
      if (std::isfinite(row.range_m)) ++after_finite;
    }
  }
  EXPECT_GT(before, 300);  // 30 s to 66 s at 10 Hz: 360 pings
  EXPECT_EQ(after, 66);  // cycles from 66 s to 72.5 s at 10 Hz
  EXPECT_EQ(after_finite, 0);
  EXPECT_GT(mirror_after_finite, 60);
  // Port 4 stuck from 50 s at its last reading; port 8 saturated (full scale) from 67 s.
  double last_free = NAN, stuck = NAN;
  std::set<double> free_values;
  int n_stuck = 0, n_saturated = 0;
  bool constant = true, saturated = true, saturated_early = false;
  for (const auto& row : cr.pressure()) {
    if (row.t_s < 50) {
      last_free = row.p_abs_pa[4];
      free_values.insert(row.p_abs_pa[4]);
    } else {
      if (std::isnan(stuck)) stuck = row.p_abs_pa[4];
      constant = constant && row.p_abs_pa[4] == stuck;
      ++n_stuck;
    }
    if (row.t_s >= 67) {
      saturated = saturated && row.p_abs_pa[8] == 120000.0;
      ++n_saturated;
    } else {
      saturated_early = saturated_early || row.p_abs_pa[8] > 110000.0;
    }
  }
  EXPECT_EQ(n_stuck, 226);     // 50 s to 72.5 s at 10 Hz, both ends
  EXPECT_EQ(n_saturated, 56);  // 67 s to 72.5 s
  EXPECT_GT(free_values.size(), 5u);  // the free port's reading moves (noise, drift, wake)
  EXPECT_EQ(stuck, last_free);
  EXPECT_TRUE(constant);
  EXPECT_TRUE(saturated);
  EXPECT_FALSE(saturated_early);
  // Black for 64 <= t < 65.5 s (read noise of a covered lens), frozen for 69 <= t < 71 s (the
  // frame of 68.75 s repeated); every other frame is a new, lit image.
  data::ObservationOptions oo;
  oo.pressure_window_samples = 4;
  int n_black = 0, n_frozen = 0, n_live = 0;
  cv::Mat last_live;
  for (std::size_t f = 0; f < cr.frame_count(); ++f) {
    const double t = cr.frame_time_s(f);
    const Observation obs = cr.observation(f, oo);
    ASSERT_TRUE(obs.stereo.has_value());
    const cv::Mat& left = obs.stereo->left;
    const double mean = cv::mean(left)[1];
    if (t >= 64 && t < 65.5) {
      ++n_black;
      EXPECT_LT(mean, 5.0) << t;
    } else if (t >= 69 && t < 71) {
      ++n_frozen;
      ASSERT_FALSE(last_live.empty());
      EXPECT_EQ(cv::norm(left, last_live, cv::NORM_L1), 0.0) << t;
    } else {
      ++n_live;
      EXPECT_GT(mean, 10.0) << t;
      if (!last_live.empty()) EXPECT_GT(cv::norm(left, last_live, cv::NORM_L1), 0.0) << t;
      last_live = left.clone();
    }
  }
  EXPECT_EQ(n_black, 6);
  EXPECT_EQ(n_frozen, 8);
  EXPECT_EQ(n_live, 26);
  fs::remove_all(dir);
}

// Keeps the pressure samples of a case.
struct PressureRecorder : CaseSink {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> p_pa;
  std::vector<bool> still;
  void add_frame(double, const cv::Mat&, const cv::Mat&) override {}
  void add_range(double, int, double) override {}
  void add_pressure(double t, const Eigen::VectorXd& p, bool s) override {
    t_s.push_back(t);
    p_pa.push_back(p);
    still.push_back(s);
  }
  void add_truth(double, const GroundTruth&) override {}
  void commit() override {}
};

// The one head heave reaches the ports: in the river's still water (no wake), the ports' mean
// pressure follows -rho g HeadMotion::heave_m(t), the case's drawn phase included, with the
// hydrostatic slope rho g = 998 * 9.81 = 9790 Pa/m. The same HeadMotion poses the camera and
// the rangers (Simulator::run_case hands every model head_motion(spec).T_world_head_at(t)).
TEST(Simulator, PressureFollowsTheOneHeadHeave) {
  const Simulator sim(small_config({"water.preset=river", "cases.only=[x100_y190_S]", "timeline.still_water_s=10",
                                    "timeline.frames_per_case=1"}));
  const CaseSpec& spec = sim.cases().at(0);
  PressureRecorder rec;
  sim.run_case(spec, rec);
  const HeadMotion head = sim.head_motion(spec);
  std::vector<double> h, s;
  for (std::size_t k = 0; k < rec.t_s.size(); ++k)
    if (rec.still[k]) {
      h.push_back(head.heave_m(rec.t_s[k]));
      s.push_back(rec.p_pa[k].mean());
    }
  ASSERT_EQ(h.size(), 100u);  // 10 s at 10 Hz: four heave periods
  const auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    return m;
  };
  const double mh = mean(h), ms = mean(s);
  double shh = 0, sss = 0, shs = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    shh += (h[k] - mh) * (h[k] - mh);
    sss += (s[k] - ms) * (s[k] - ms);
    shs += (h[k] - mh) * (s[k] - ms);
  }
  const double slope = shs / shh, corr = shs / std::sqrt(shh * sss);
  std::printf("ports' mean pressure vs head heave: slope %.0f Pa/m, correlation %.4f (phase %.3f rad)\n", slope, corr,
              head.phase_rad());
  EXPECT_NEAR(slope, -998 * 9.81, 0.03 * 998 * 9.81);
  EXPECT_LT(corr, -0.98);
  // The head's pose is the mounting pose raised by that heave, nothing else.
  const Eigen::Isometry3d T = head.T_world_head_at(12.3), T0 = sim.config().rig.T_world_head_iso();
  EXPECT_TRUE(T.linear().isApprox(T0.linear()));
  EXPECT_NEAR((T.translation() - T0.translation() - Eigen::Vector3d(0, 0, head.heave_m(12.3))).norm(), 0.0, 1e-12);
  EXPECT_GT(std::abs(head.heave_m(12.3)) + std::abs(head.heave_m(12.9)), 1e-3);
}

// A moving leader records where it is at every frame: it moves at its speed, turns at its rate
// (no heading wander here, so the turn is exact) and has come far from its grid pose.
TEST(Simulator, MovingLeaderRecordsItsTruth) {
  const fs::path dir = temp_dir("traj");
  SimConfig config = SimConfig::load(kConfigs + "trajectory.yaml",
                                     {"cases.only=[traj_x100_y170_L]", "timeline.frames_per_case=20",
                                      "camera.width_px=64", "camera.height_px=48", "trajectory.speed_mps=0.05",
                                      "trajectory.wander_deg=0"});
  write_dataset(config, dir, 1);
  const data::DatasetReader reader(dir.string());
  const data::CaseReader cr = reader.open_case("traj_x100_y170_L");
  ASSERT_EQ(cr.frame_count(), 20u);
  // Frame to frame (0.25 s): 5 cm/s x 0.25 s = 12.5 mm along the path (the chord of a 1.5 deg/s
  // arc is shorter by 2e-8 m), and a left turn of 1.5 deg/s x 0.25 s = 0.375 deg.
  for (std::size_t f = 1; f < cr.frame_count(); ++f) {
    const GroundTruth a = cr.truth_at(cr.frame_time_s(f - 1)), b = cr.truth_at(cr.frame_time_s(f));
    EXPECT_NEAR(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m), 0.05 * 0.25, 1e-6) << f;
    EXPECT_NEAR(b.heading_rad - a.heading_rad, 1.5 * M_PI / 180 * 0.25, 1e-9) << f;
  }
  // 32 s of run-in plus 4.75 s of frames at 5 cm/s: 1.84 m of path. Reflected off the grid's
  // bounds, it ends 1.13 m from its grid pose: well over a metre.
  const GroundTruth start = cr.header().truth;
  const GroundTruth last = cr.truth_at(cr.frame_time_s(cr.frame_count() - 1));
  EXPECT_EQ(start.x_m, 1.0);
  EXPECT_EQ(start.y_m, 1.7);
  EXPECT_GT(std::hypot(last.x_m - start.x_m, last.y_m - start.y_m), 1.0);
  EXPECT_TRUE(data::check_dataset(dir.string()).empty());
  fs::remove_all(dir);
}

// The physics as it lands in the files: the wake seen in pressure.csv (after the reader's
// still-water baseline) and the range noise in acoustic.csv, on simulated cases.
double run_rms_over_still_rms(const data::CaseReader& cr) {
  const Eigen::VectorXd base = cr.baseline_pa();
  double still = 0, run = 0;
  int n_still = 0, n_run = 0;
  const double start = cr.header().environment["propellers_start_s"].as<double>();
  for (const auto& row : cr.pressure()) {
    const double ss = (row.p_abs_pa - base).squaredNorm();
    if (row.still) {
      still += ss;
      n_still += static_cast<int>(base.size());
    } else if (row.t_s >= start + 10) {  // once the wake has arrived
      run += ss;
      n_run += static_cast<int>(base.size());
    }
  }
  return std::sqrt(run / n_run) / std::sqrt(still / n_still);
}

TEST(Simulator, WakeAndRangeNoiseInTheWrittenData) {
  const fs::path dir = temp_dir("physics");
  write_dataset(small_config({"cases.only=[x100_y070_S, x100_y170_S, x100_y290_S]", "timeline.still_water_s=30",
                              "timeline.camera_start_after_run_s=20", "timeline.frames_per_case=1"}),
                dir, 2);
  const data::DatasetReader reader(dir.string());
  const double near = run_rms_over_still_rms(reader.open_case("x100_y070_S"));
  const double mid = run_rms_over_still_rms(reader.open_case("x100_y170_S"));
  const double far = run_rms_over_still_rms(reader.open_case("x100_y290_S"));
  EXPECT_GE(near, 10.0);
  EXPECT_LE(mid, 2.0);
  EXPECT_LE(far, 2.0);
  // Range noise: the inner beams' readings of the target straight ahead, near and far.
  auto spread = [&](const std::string& id, double expected_m) {
    std::vector<double> r;
    const auto c = reader.open_case(id);  // iterating open_case(id).acoustic() read a destroyed reader
    for (const auto& row : c.acoustic())
      if ((row.sensor == 1 || row.sensor == 2) && std::abs(row.range_m - expected_m) < 0.05) r.push_back(row.range_m);
    double m = 0;
    for (double v : r) m += v / static_cast<double>(r.size());
    double var = 0;
    for (double v : r) var += (v - m) * (v - m) / static_cast<double>(r.size() - 1);
    EXPECT_GT(r.size(), 200u) << id;
    return std::sqrt(var);
  };
  const double sd_near = spread("x100_y070_S", 0.20);
  const double sd_far = spread("x100_y290_S", 2.40);
  std::printf("wake RMS / still-water RMS: y=0.7 %.2f, y=1.7 %.2f, y=2.9 %.2f; range SD near %.2f mm, far %.2f mm\n",
              near, mid, far, 1e3 * sd_near, 1e3 * sd_far);
  EXPECT_GT(sd_far, 1.3 * sd_near) << sd_near << " vs " << sd_far;
  fs::remove_all(dir);
}

TEST(SimulateCommand, WritesACheckedDatasetAndKeepsAnExistingOne) {
  const fs::path dir = temp_dir("cli");
  const std::string cli = TRIFUSE_CLI_PATH;
  const std::string base = cli + " -q simulate " + kConfigs + "quick.yaml --out " + dir.string() +
                           " --set cases.limit=2 --set timeline.frames_per_case=2 --set camera.width_px=64"
                           " --set camera.height_px=48";
  ASSERT_EQ(std::system(base.c_str()), 0);
  EXPECT_EQ(std::system((cli + " -q dataset check " + dir.string() + " > /dev/null").c_str()), 0);
  // A second run without --overwrite refuses and leaves the dataset as it was.
  const auto before = read_tree(dir);
  EXPECT_NE(std::system((base + " 2> /dev/null").c_str()), 0);
  // A bad override fails before anything is written.
  EXPECT_NE(std::system((base + " --overwrite --set camera.bogus=1 2> /dev/null").c_str()), 0);
  EXPECT_EQ(read_tree(dir), before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trifuse::sim
