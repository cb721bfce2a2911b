#include "trifuse/sim/sim_config.hpp"

#include "trifuse/core/config.hpp"

namespace trifuse::sim {

std::vector<Problem> Timeline::validate() const {
  Problems p;
  p.require(still_water_s > 0, "still_water_s", "must be > 0 (the baseline needs still water)");
  p.require(camera_start_after_run_s >= 0, "camera_start_after_run_s", "must be >= 0");
  p.require(frames_per_case > 0, "frames_per_case", "must be > 0");
  p.require(tail_s >= 0, "tail_s", "must be >= 0");
  return p.take();
}

std::vector<Problem> TrajectoryOptions::validate() const {
  Problems p;
  p.require(speed_mps >= 0 && speed_mps < 1, "speed_mps", "must be in [0, 1)");
  p.require(turn_rate_deg_s >= 0, "turn_rate_deg_s", "must be >= 0");
  p.require(wander_period_s > 0, "wander_period_s", "must be > 0");
  return p.take();
}

std::vector<Problem> VibrationOptions::validate() const {
  Problems p;
  p.require(amplitude_m >= 0 && amplitude_m < 0.05, "amplitude_m", "must be in [0, 0.05)");
  p.require(frequency_hz > 0, "frequency_hz", "must be > 0");
  return p.take();
}

std::vector<Problem> OutputOptions::validate() const {
  Problems p;
  p.require(image_format == "jpeg" || image_format == "png", "image_format", "must be jpeg or png");
  p.require(jpeg_quality >= 1 && jpeg_quality <= 100, "jpeg_quality", "must be in [1, 100]");
  return p.take();
}

std::vector<Problem> SimConfig::validate() const {
  Problems p;
  p.require(threads >= 0, "threads", "must be >= 0");
  p.nested("rig", rig.validate());
  p.nested("pool", pool.validate());
  p.nested("target", target.validate());
  p.nested("propulsion", propulsion.validate());
  p.nested("water", water.validate());
  p.nested("timeline", timeline.validate());
  p.nested("cases", cases.validate());
  p.nested("camera", camera.validate());
  p.nested("acoustic", acoustic.validate());
  p.nested("wake", wake.validate());
  p.nested("pressure", pressure.validate());
  p.nested("vibration", vibration.validate());
  p.nested("trajectory", trajectory.validate());
  p.nested("output", output.validate());
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "]";
    p.nested(key, faults[i].validate());
    const bool ranger = faults[i].kind == FaultKind::kDeadRanger;
    const bool port = faults[i].kind == FaultKind::kPressureStuck || faults[i].kind == FaultKind::kPressureSaturated;
    if (ranger)
      p.require(static_cast<std::size_t>(faults[i].sensor) < rig.rangers.size(), key + ".sensor",
                "no such ranger (rig has " + std::to_string(rig.rangers.size()) + ")");
    if (port)
      p.require(static_cast<std::size_t>(faults[i].sensor) < rig.pressure_ports.size(), key + ".sensor",
                "no such pressure port (rig has " + std::to_string(rig.pressure_ports.size()) + ")");
  }
  // The simulator pings the rangers one after another in one cycle (src/sim/simulator.cpp), so
  // they must share one rate: a differing rate_hz would be ignored without a word.
  for (std::size_t i = 1; i < rig.rangers.size(); ++i)
    p.require(rig.rangers[i].rate_hz == rig.rangers[0].rate_hz, "rig.rangers[" + std::to_string(i) + "].rate_hz",
              "the simulator pings all rangers in one cycle: rate_hz must equal rangers[0]'s (" +
                  format_number(rig.rangers[0].rate_hz) + "), got " + format_number(rig.rangers[i].rate_hz));
  for (const auto& port : rig.pressure_ports)
    if (port.position_head_m.norm() > 0.5) p.add("rig.pressure_ports", "a port lies more than 0.5 m from the head");
  return p.take();
}

namespace {

// A section with presets (`water: {preset: river, ...}`): the preset gives the section's starting
// values, its other keys apply on top. Consumes the `preset` key of `node`, keeping the marks
// (file lines) of every other key.
template <class T>
void take_preset(YAML::Node& node, const char* section, const std::vector<std::pair<std::string, T>>& presets,
                 T& target, const std::string& source) {
  if (!node.IsMap()) return;
  YAML::Node sec = node[section];
  if (!sec.IsDefined() || !sec.IsMap() || !sec["preset"].IsDefined()) return;
  const YAML::Node preset = sec["preset"];
  const std::string name = preset.IsScalar() ? preset.Scalar() : std::string();
  std::string known;
  bool found = false;
  for (const auto& [preset_name, value] : presets) {
    known += (known.empty() ? "" : ", ") + preset_name;
    if (preset_name == name) {
      target = value;
      found = true;
    }
  }
  if (!found)
    throw ConfigError({config::location(source, preset) + ": " + section + ".preset: unknown preset '" + name + "' (" +
                       known + ")"});
  sec.remove("preset");
}

void take_presets(SimConfig& c, YAML::Node& node, const std::string& source) {
  take_preset<Water>(node, "water", {{"pool", Water::pool()}, {"river", Water::river()}}, c.water, source);
  take_preset<AcousticSimOptions>(node, "acoustic", {{"pool", AcousticSimOptions{}}, {"river", AcousticSimOptions::river()}},
                                  c.acoustic, source);
}

}  // namespace

SimConfig SimConfig::from_yaml(YAML::Node node, const std::string& source) {
  SimConfig c;
  take_presets(c, node, source);
  config::load_into(c, node, source);
  return c;
}

SimConfig SimConfig::load(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node node = config::load_file(path);
  // A preset chosen on the command line replaces the file's before anything else applies.
  std::vector<std::string> rest;
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (key == "water.preset" || key == "acoustic.preset")
      config::apply_override(node, o);
    else
      rest.push_back(o);
  }
  SimConfig c;
  take_presets(c, node, path);
  config::load_with_overrides(c, node, path, rest);
  return c;
}

YAML::Node SimConfig::to_yaml() const { return config::to_yaml(*this); }

}  // namespace trifuse::sim
