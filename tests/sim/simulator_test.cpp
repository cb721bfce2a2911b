// The simulator end to end: configs, determinism, faults, moving leaders, the CLI.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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

TEST(Simulator, FaultsShowInTheData) {
  const fs::path dir = temp_dir("faults");
  SimConfig config = SimConfig::load(kConfigs + "faults.yaml",
                                     {"cases.only=[x100_y090_S]", "timeline.frames_per_case=40", "camera.width_px=64",
                                      "camera.height_px=48"});
  write_dataset(config, dir, 1);
  const data::DatasetReader reader(dir.string());
  const data::CaseReader cr = reader.open_case("x100_y090_S");
  // Dead ranger 1 from 66 s: only NaN after; it heard the target before.
  int before = 0, after_finite = 0;
  for (const auto& row : cr.acoustic()) {
    if (row.sensor != 1) continue;
    if (row.t_s < 66 && std::isfinite(row.range_m)) ++before;
    if (row.t_s >= 66 && std::isfinite(row.range_m)) ++after_finite;
  }
  EXPECT_GT(before, 100);
  EXPECT_EQ(after_finite, 0);
  // Port 4 stuck from 50 s; port 8 saturated from 67 s.
  double stuck = NAN;
  bool constant = true, saturated = true;
  for (const auto& row : cr.pressure()) {
    if (row.t_s >= 50) {
      if (std::isnan(stuck)) stuck = row.p_abs_pa[4];
      constant = constant && row.p_abs_pa[4] == stuck;
    }
    if (row.t_s >= 67) saturated = saturated && row.p_abs_pa[8] == 120000.0;
  }
  EXPECT_TRUE(constant);
  EXPECT_TRUE(saturated);
  // Black between 64 and 65.5 s, frozen between 69 and 71 s.
  data::ObservationOptions oo;
  oo.pressure_window_samples = 4;
  for (std::size_t f = 0; f < cr.frame_count(); ++f) {
    const double t = cr.frame_time_s(f);
    const Observation obs = cr.observation(f, oo);
    ASSERT_TRUE(obs.stereo.has_value());
    const double mean = cv::mean(obs.stereo->left)[1];
    if (t >= 64 && t < 65.5) EXPECT_LT(mean, 5.0) << t;
    if (t < 64) EXPECT_GT(mean, 10.0) << t;
    if (t > 69.1 && t < 71) {
      const Observation prev = cr.observation(f - 1, oo);
      EXPECT_EQ(cv::norm(obs.stereo->left, prev.stereo->left, cv::NORM_L1), 0.0) << t;
    }
  }
  fs::remove_all(dir);
}

TEST(Simulator, MovingLeaderRecordsItsTruth) {
  const fs::path dir = temp_dir("traj");
  SimConfig config = SimConfig::load(kConfigs + "trajectory.yaml",
                                     {"cases.only=[traj_x100_y170_L]", "timeline.frames_per_case=20",
                                      "camera.width_px=64", "camera.height_px=48", "trajectory.speed_mps=0.05"});
  write_dataset(config, dir, 1);
  const data::DatasetReader reader(dir.string());
  const data::CaseReader cr = reader.open_case("traj_x100_y170_L");
  const GroundTruth first = cr.truth_at(cr.frame_time_s(0));
  const GroundTruth last = cr.truth_at(cr.frame_time_s(cr.frame_count() - 1));
  // 32 s of run-in plus 5 s of frames at 5 cm/s: well over a metre... bounded by the grid.
  EXPECT_GT(std::hypot(last.x_m - first.x_m, last.y_m - first.y_m), 0.1);
  EXPECT_GT(last.heading_rad, first.heading_rad);  // a left turn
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
