// Uses an installed trifuse: loads a rig from YAML, applies an override, and casts the
// centre ranger's beam axis at a simulated leader.
#include <cstdio>
#include <exception>

#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/scene.hpp"

int main(int argc, char** argv) {
  try {
    trifuse::SensorRig rig = trifuse::SensorRig::paper_default();
    if (argc > 1) {
      YAML::Node node = trifuse::config::load_file(argv[1]);
      trifuse::config::apply_override(node, "rangers[1].yaw_deg=0");
      rig = trifuse::SensorRig::from_yaml(node, argv[1]);
    }
    trifuse::sim::TargetPose pose;
    pose.x_m = 1.0;
    pose.y_m = 1.9;
    const trifuse::sim::Scene scene({}, {}, pose);
    const Eigen::Isometry3d T = rig.T_world_head_iso();
    const auto& ranger = rig.rangers.at(1);
    const trifuse::sim::Ray ray{T * ranger.position_head_m, T.linear() * ranger.axis_head()};
    const trifuse::sim::Hit hit = scene.intersect(ray);
    std::printf("trifuse %s: %zu rangers, %zu ports; ranger %s hits %s at %.3f m\n", trifuse::build_info::kVersion,
                rig.rangers.size(), rig.pressure_ports.size(), ranger.name.c_str(),
                trifuse::sim::is_target(hit.material) ? "the leader" : "the pool", hit.t);
    return trifuse::sim::is_target(hit.material) ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
