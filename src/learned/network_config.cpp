#include "trifuse/learned/network_config.hpp"

#include <cmath>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {

namespace {

std::string num(double v) { return format_number(v); }

void validate_input(const InputConfig& in, Problems& p) {
  p.require(in.size_px >= 32, "input.size_px", "must be >= 32 (got " + std::to_string(in.size_px) + ")");
  p.require(in.rangers >= 1, "input.rangers", "must be >= 1 (got " + std::to_string(in.rangers) + ")");
  p.require(in.pressure_ports >= 1, "input.pressure_ports",
            "must be >= 1 (got " + std::to_string(in.pressure_ports) + ")");
  p.require(in.pressure_samples >= 2, "input.pressure_samples",
            "must be >= 2 (got " + std::to_string(in.pressure_samples) + ")");
  p.require(in.pressure_period_s > 0 && std::isfinite(in.pressure_period_s), "input.pressure_period_s",
            "must be > 0 (got " + num(in.pressure_period_s) + ")");
  p.require(in.pressure_scale_pa > 0 && std::isfinite(in.pressure_scale_pa), "input.pressure_scale_pa",
            "must be > 0 (got " + num(in.pressure_scale_pa) + ")");
  p.require(in.range_scale_m > 0 && std::isfinite(in.range_scale_m), "input.range_scale_m",
            "must be > 0 (got " + num(in.range_scale_m) + ")");
}

void validate_oafem(const OafemConfig& o, Problems& p) {
  p.require(o.stem_channels >= 1, "oafem.stem_channels", "must be >= 1 (got " + std::to_string(o.stem_channels) + ")");
  p.require(!o.stages.empty(), "oafem.stages", "must list at least one stage");
  p.require(o.cheap_ratio > 0 && o.cheap_ratio < 1, "oafem.cheap_ratio", "must be in (0, 1) (got " + num(o.cheap_ratio) + ")");
  p.require(o.intrinsic_group_width_factor > 0 && o.intrinsic_group_width_factor <= 1,
            "oafem.intrinsic_group_width_factor",
            "must be in (0, 1] (got " + num(o.intrinsic_group_width_factor) + ")");
  const bool ratios_ok = o.cheap_ratio > 0 && o.cheap_ratio < 1 && o.intrinsic_group_width_factor > 0;
  for (std::size_t i = 0; i < o.stages.size(); ++i) {
    const auto& s = o.stages[i];
    const std::string key = "oafem.stages[" + std::to_string(i) + "]";
    p.require(s.out_channels >= 2, key + ".out_channels", "must be >= 2 (got " + std::to_string(s.out_channels) + ")");
    p.require(s.intrinsic_blocks >= 1, key + ".intrinsic_blocks",
              "must be >= 1 (got " + std::to_string(s.intrinsic_blocks) + ")");
    p.require(s.group_width >= 1, key + ".group_width", "must be >= 1 (got " + std::to_string(s.group_width) + ")");
    if (s.out_channels < 2 || s.group_width < 1 || !ratios_ok) continue;
    p.require(s.out_channels % std::min(s.out_channels, s.group_width) == 0, key + ".group_width",
              "out_channels (" + std::to_string(s.out_channels) + ") must be a multiple of the group width (" +
                  std::to_string(s.group_width) + ")");
    const GhostSplit split = ghost_split(s, o);
    if (split.intrinsic_group_width < 1)
      p.add(key + ".group_width", "floor(intrinsic_group_width_factor * group_width) must be >= 1");
    else if (split.intrinsic < 1 || split.cheap < 1)
      p.add(key + ".out_channels", "splits into " + std::to_string(split.intrinsic) + " intrinsic and " +
                                       std::to_string(split.cheap) + " cheap channels; both must be >= 1");
  }
  p.require(o.conv5_channels >= 1, "oafem.conv5_channels", "must be >= 1 (got " + std::to_string(o.conv5_channels) + ")");
  p.require(o.head_hidden_channels >= 1, "oafem.head_hidden_channels",
            "must be >= 1 (got " + std::to_string(o.head_hidden_channels) + ")");
  p.require(o.feature_channels >= 1, "oafem.feature_channels",
            "must be >= 1 (got " + std::to_string(o.feature_channels) + ")");
}

void validate_pfem(const PfemConfig& f, Problems& p) {
  p.require(!f.conv_channels.empty(), "pfem.conv_channels", "must list at least one layer");
  for (std::size_t i = 0; i < f.conv_channels.size(); ++i)
    p.require(f.conv_channels[i] >= 1, "pfem.conv_channels[" + std::to_string(i) + "]",
              "must be >= 1 (got " + std::to_string(f.conv_channels[i]) + ")");
  p.require(f.kernel_size >= 1 && f.kernel_size % 2 == 1, "pfem.kernel_size",
            "must be odd and >= 1 (got " + std::to_string(f.kernel_size) + ")");
  p.require(f.lstm_hidden >= 1, "pfem.lstm_hidden", "must be >= 1 (got " + std::to_string(f.lstm_hidden) + ")");
  p.require(f.lstm_layers >= 1, "pfem.lstm_layers", "must be >= 1 (got " + std::to_string(f.lstm_layers) + ")");
  p.require(f.cnn_feature_channels >= 1, "pfem.cnn_feature_channels",
            "must be >= 1 (got " + std::to_string(f.cnn_feature_channels) + ")");
}

void validate_head(const HeadConfig& h, Problems& p) {
  p.require(!h.channels.empty(), "head.channels", "must list at least one layer");
  for (std::size_t i = 0; i < h.channels.size(); ++i)
    p.require(h.channels[i] >= 1, "head.channels[" + std::to_string(i) + "]",
              "must be >= 1 (got " + std::to_string(h.channels[i]) + ")");
  p.require(h.dropout >= 0 && h.dropout < 1, "head.dropout", "must be in [0, 1) (got " + num(h.dropout) + ")");
}

}  // namespace

GhostSplit ghost_split(const GhostStageConfig& stage, const OafemConfig& oafem) {
  GhostSplit s;
  s.intrinsic_group_width = static_cast<int>(std::floor(oafem.intrinsic_group_width_factor * stage.group_width));
  if (s.intrinsic_group_width < 1) return s;
  s.intrinsic = static_cast<int>(std::floor(stage.out_channels * (1.0 - oafem.cheap_ratio) / s.intrinsic_group_width)) *
                s.intrinsic_group_width;
  s.cheap = stage.out_channels - s.intrinsic;
  return s;
}

std::vector<Problem> NetworkConfig::validate() const {
  Problems p;
  validate_input(input, p);
  validate_oafem(oafem, p);
  validate_pfem(pfem, p);
  validate_head(head, p);
  p.nested("oafm", oafm.validate());
  if (acoustic_features == AcousticFeatures::kHeatmapAndRanges && !uses_acoustic())
    p.add("acoustic_features", "heatmap_and_ranges needs the acoustic modality (modalities: optical_acoustic or "
                               "optical_acoustic_pressure)");
  if (fusion == Fusion::kLate && modalities != ModalitySet::kAll)
    p.add("fusion", "late fusion combines the image and pressure branches: it needs modalities: "
                    "optical_acoustic_pressure");
  return p.take();
}

NetworkConfig NetworkConfig::load(const std::string& path, const std::vector<std::string>& overrides) {
  const YAML::Node node = config::load_file(path);
  NetworkConfig cfg;
  config::load_with_overrides(cfg, node, path, overrides);
  return cfg;
}

}  // namespace trifuse::learned
