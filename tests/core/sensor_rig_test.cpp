#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "trifuse/core/config.hpp"
#include "trifuse/core/sensor_rig.hpp"

namespace trifuse {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("trifuse_rig_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(SensorRig, PaperDefaultMatchesThePaper) {
  const SensorRig rig = SensorRig::paper_default();
  EXPECT_TRUE(rig.validate().empty());
  EXPECT_EQ(rig.rangers.size(), 4u);
  EXPECT_EQ(rig.pressure_ports.size(), 9u);
  EXPECT_NEAR(rig.camera.baseline_m(), 0.06, 1e-12);
  // 90 deg in air behind a flat port: about 73.7 deg in water.
  EXPECT_NEAR(rig.camera.intrinsics.horizontal_fov_rad() * 180 / M_PI, 73.74, 0.05);
  // Ranger axes: yaw positive toward +x.
  EXPECT_GT(rig.rangers[3].axis_head().x(), 0.0);
  EXPECT_NEAR(rig.rangers[0].axis_head().norm(), 1.0, 1e-12);
}

TEST(SensorRig, YamlRoundTripIsExact) {
  SensorRig rig = SensorRig::paper_default();
  rig.camera.intrinsics = rig.camera.intrinsics.scaled_to(640, 480);
  rig.camera.intrinsics.distortion << 0.1, -0.02, 0.001, 0.0, 0.003;
  rig.rangers[1].yaw_deg = -4.5;
  rig.rangers[2].half_angle_deg = 12.25;
  rig.pressure_ports[4].facing_head = Eigen::Vector3d(0.0, 0.6, 0.8);
  rig.T_world_head.rpy_deg = Eigen::Vector3d(0, 0, 1.0 / 3.0);

  const fs::path dir = temp_dir("roundtrip");
  const std::string path = (dir / "rig.yaml").string();
  rig.save(path);
  const SensorRig back = SensorRig::load(path);
  EXPECT_EQ(config::dump(back.to_yaml()), config::dump(rig.to_yaml()));
  EXPECT_EQ(back.camera.intrinsics.width_px, 640);
  EXPECT_EQ(back.camera.intrinsics.distortion, rig.camera.intrinsics.distortion);
  EXPECT_EQ(back.rangers[2].half_angle_deg, 12.25);
  EXPECT_EQ(back.pressure_ports[4].facing_head, rig.pressure_ports[4].facing_head);
  EXPECT_EQ(back.T_world_head.rpy_deg, rig.T_world_head.rpy_deg);
  // No temporary file is left beside the target.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(SensorRig, UnknownKeyAndWrongTypeAreRejectedWithTheirPath) {
  const fs::path dir = temp_dir("bad");
  const std::string path = (dir / "rig.yaml").string();
  std::ofstream(path) << "camera:\n  intrinsics:\n    width_px: wide\n"
                         "rangers:\n  - name: a0\n    yaw_degrees: 5\n";
  try {
    SensorRig::load(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":3:15: camera.intrinsics.width_px: expected an integer"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("rangers[0].yaw_degrees: unknown key"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(SensorRig, ValidateListsEveryProblem) {
  SensorRig rig = SensorRig::paper_default();
  rig.camera.intrinsics.fx_px = -1;
  rig.rangers[0].half_angle_deg = 95;
  rig.rangers[1].name = rig.rangers[0].name;
  rig.rangers[2].max_range_m = 0.05;
  rig.pressure_ports[3].facing_head = Eigen::Vector3d(0, 2, 0);
  const auto problems = rig.validate();
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0].key, "camera.intrinsics.fx_px");
  EXPECT_EQ(problems[1].key, "rangers[0].half_angle_deg");
  EXPECT_EQ(problems[2].key, "rangers[1].name");
  EXPECT_EQ(problems[3].key, "rangers[2].max_range_m");
  EXPECT_EQ(problems[4].key, "pressure_ports[3].facing_head");
}

TEST(SensorRig, PartialFileOverridesThePaperRig) {
  const SensorRig rig = SensorRig::from_yaml(config::load_string("pressure_rate_hz: 20\n", "r.yaml"), "r.yaml");
  EXPECT_EQ(rig.pressure_rate_hz, 20.0);
  EXPECT_EQ(rig.rangers.size(), 4u);
}

TEST(Pose3, IsometryRoundTrip) {
  Pose3 p;
  p.translation_m = Eigen::Vector3d(0.1, -0.2, 0.3);
  p.rpy_deg = Eigen::Vector3d(10, -20, 30);
  const Pose3 q = Pose3::from_isometry(p.isometry());
  EXPECT_TRUE(q.rpy_deg.isApprox(p.rpy_deg, 1e-9));
  EXPECT_TRUE(q.translation_m.isApprox(p.translation_m));
}

TEST(StereoCamera, OpticalFrameLooksAlongHeadForward) {
  const SensorRig rig = SensorRig::paper_default();
  const Eigen::Isometry3d T = rig.camera.T_head_left_optical();
  // Optical z (viewing direction) is head +y, optical y (image down) is head -z.
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
}

}  // namespace
}  // namespace trifuse
