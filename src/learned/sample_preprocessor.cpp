#include "trifuse/learned/sample_preprocessor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "trifuse/core/error.hpp"
#include "trifuse/core/range_consensus.hpp"

namespace trifuse::learned {

namespace {

NetworkConfig checked(const NetworkConfig& cfg, const SensorRig& rig) {
  Problems p;
  for (const auto& problem : cfg.validate()) p.add(problem.key, problem.message);
  if (cfg.uses_acoustic())
    p.require(static_cast<int>(rig.rangers.size()) == cfg.input.rangers, "input.rangers",
              "the model expects " + std::to_string(cfg.input.rangers) + " rangers, the rig has " +
                  std::to_string(rig.rangers.size()));
  if (cfg.uses_pressure())
    p.require(static_cast<int>(rig.pressure_ports.size()) == cfg.input.pressure_ports, "input.pressure_ports",
              "the model expects " + std::to_string(cfg.input.pressure_ports) + " pressure ports, the rig has " +
                  std::to_string(rig.pressure_ports.size()));
  if (!p.list().empty()) {
    std::vector<std::string> lines;
    for (const auto& problem : p.list()) lines.push_back(problem.to_string());
    throw ConfigError(lines);
  }
  return cfg;
}

SampleLayout layout_of(const NetworkConfig& cfg) {
  SampleLayout l;
  const auto n = static_cast<std::size_t>(cfg.input.size_px);
  l.size_px = cfg.input.size_px;
  if (cfg.uses_image()) l.rgb_bytes = 3 * n * n;
  if (cfg.uses_acoustic()) l.heatmap_bytes = n * n;
  if (cfg.uses_pressure())
    l.pressure_values = static_cast<std::size_t>(cfg.input.pressure_ports) * static_cast<std::size_t>(cfg.input.pressure_samples);
  l.range_values = static_cast<std::size_t>(cfg.range_features());
  return l;
}

}  // namespace

std::size_t image_floats(const SampleLayout& l) {
  const auto hw = static_cast<std::size_t>(l.size_px) * static_cast<std::size_t>(l.size_px);
  return l.rgb_bytes == 0 ? 0 : l.rgb_bytes + (l.heatmap_bytes ? hw : 0);
}

void decode_image(const SampleLayout& l, const std::uint8_t* rgb, const std::uint8_t* heatmap, float* out) {
  constexpr float kInv255 = 1.0f / 255.0f;
  for (std::size_t k = 0; k < l.rgb_bytes; ++k) out[k] = rgb[k] * kInv255;
  if (l.rgb_bytes && l.heatmap_bytes)
    for (std::size_t k = 0; k < l.heatmap_bytes; ++k) out[l.rgb_bytes + k] = heatmap[k] * kInv255;
}

std::array<float, 3> network_target(const GroundTruth& truth) {
  return {static_cast<float>(truth.px_n()), static_cast<float>(truth.py_n()), static_cast<float>(truth.d())};
}

SamplePreprocessor::SamplePreprocessor(const NetworkConfig& cfg, const SensorRig& rig, bool range_consensus)
    : cfg_(checked(cfg, rig)),
      range_consensus_(range_consensus),
      rig_yaml_(config::dump(rig.to_yaml())),
      oafm_(rig, cfg.input.size_px, cfg.input.size_px, cfg.oafm),
      pressure_(cfg.input, rig.pressure_rate_hz),
      layout_(layout_of(cfg)) {}

Eigen::VectorXd SamplePreprocessor::measured_ranges(const Observation& obs) const {
  Eigen::VectorXd r = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(oafm_.rangers()),
                                                std::numeric_limits<double>::quiet_NaN());
  if (!obs.ranges || obs.ranges->range_m.size() != r.size()) return r;
  RangeReadings agreed;
  if (range_consensus_ && !consensus_ranges(*obs.ranges, RangeConsensusOptions{}, agreed)) return agreed.range_m;
  return obs.ranges->range_m;
}

void SamplePreprocessor::preprocess_sensors(const Observation& obs, PreprocessedSample& out) const {
  out.rgb.resize(layout_.rgb_bytes);
  out.pressure.resize(layout_.pressure_values);
  if (layout_.rgb_bytes > 0) {
    if (!obs.stereo) throw ModelError("sample " + obs.source + ": no stereo images");
    const cv::Mat& img = cfg_.oafm.eye == Eye::kLeft ? obs.stereo->left : obs.stereo->right;
    const cv::Mat rgb = resize_to_rgb(img, layout_.size_px, layout_.size_px);  // float in [0, 1]
    const int n = layout_.size_px;
    for (int y = 0; y < n; ++y) {
      const auto* row = rgb.ptr<cv::Vec3f>(y);
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < 3; ++c)
          out.rgb[static_cast<std::size_t>((c * n + y) * n + x)] =
              static_cast<std::uint8_t>(std::lround(std::clamp(row[x][c], 0.0f, 1.0f) * 255.0f));
    }
  }
  if (layout_.pressure_values > 0) {
    if (!obs.pressure) throw ModelError("sample " + obs.source + ": no pressure window");
    pressure_.reduce(*obs.pressure, out.pressure.data());
  }
}

void SamplePreprocessor::preprocess_ranges(const Eigen::VectorXd& ranges, PreprocessedSample& out) const {
  out.heatmap.resize(layout_.heatmap_bytes);
  out.ranges.resize(layout_.range_values);
  if (layout_.heatmap_bytes > 0) {
    const cv::Mat h = oafm_.heatmap(ranges);
    for (int y = 0; y < h.rows; ++y) {
      const float* row = h.ptr<float>(y);
      for (int x = 0; x < h.cols; ++x)
        out.heatmap[static_cast<std::size_t>(y * h.cols + x)] = static_cast<std::uint8_t>(std::lround(row[x] * 255.0f));
    }
  }
  if (layout_.range_values > 0) {
    const auto sees = oafm_.sees_target(ranges);
    const std::size_t r = sees.size();
    for (std::size_t j = 0; j < r; ++j) {
      out.ranges[j] = sees[j] ? static_cast<float>(ranges[static_cast<Eigen::Index>(j)] / cfg_.input.range_scale_m) : 0.0f;
      out.ranges[r + j] = sees[j] ? 1.0f : 0.0f;
    }
  }
}

std::string SamplePreprocessor::preprocessing_id() const {
  YAML::Node n(YAML::NodeType::Map);
  n["format"] = "trifuse.learned.samples/1";
  n["input"] = config::to_yaml(cfg_.input);
  n["modalities"] = config::to_yaml(cfg_).operator[]("modalities");
  n["acoustic_features"] = config::to_yaml(cfg_).operator[]("acoustic_features");
  n["oafm"] = config::to_yaml(cfg_.oafm);
  n["rig"] = YAML::Load(rig_yaml_);
  if (range_consensus_) n["range_consensus"] = true;  // absent when off: earlier caches keep their keys
  return config::dump(n);
}

PreprocessedSample SamplePreprocessor::preprocess(const Observation& obs) const {
  PreprocessedSample s;
  preprocess_sensors(obs, s);
  preprocess_ranges(measured_ranges(obs), s);
  return s;
}

}  // namespace trifuse::learned
