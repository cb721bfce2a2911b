// NetworkConfig: every width and switch of the paper's tri-modal network (configs/models/*.yaml).
// The defaults are NETWORK.md's configuration ([C] choices included), which reproduces the paper's
// 1.73 M parameters; the variants of the paper's ablation are keys, not code:
//   modalities         optical | optical_acoustic | pressure | optical_acoustic_pressure
//   pressure_encoder   cnn_bilstm (PFEM) | cnn (the paper's Baseline 1)
//   fusion             feature (OAPFM) | late (decision level, the paper's Baseline 2)
//   acoustic_features  heatmap | heatmap_and_ranges (beyond the paper: the valid ranges and their
//                      masks also enter the fusion head)
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "trifuse/core/config.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/learned/oafm.hpp"

namespace trifuse::learned {

/// Which sensing branches the network has.
enum class ModalitySet { kOptical, kOpticalAcoustic, kPressure, kAll };
/// What the acoustic modality contributes.
enum class AcousticFeatures { kHeatmap, kHeatmapAndRanges };
/// PFEM's encoder.
enum class PressureEncoder { kCnnBilstm, kCnn };
/// Where the branches meet.
enum class Fusion { kFeature, kLate };

/// How the rig's pressure samples become the network's window columns.
enum class PressureReduction {
  kDecimate,  ///< each column is the latest sample at or before its time
  kAverage,   ///< each column is the mean of the samples of its period (an anti-alias filter)
};

/// What the network reads: image size, and the rig's sensor counts it was built for.
struct InputConfig {
  int size_px = 112;              ///< square input image (224 in the paper)
  int rangers = 4;                ///< range readings (heatmap_and_ranges)
  int pressure_ports = 9;         ///< PFEM input channels
  int pressure_samples = 64;      ///< PFEM sequence length
  double pressure_period_s = 0.5; ///< time between window columns
  PressureReduction pressure_reduction = PressureReduction::kDecimate;
  double pressure_scale_pa = 100.0;  ///< relative pressures are divided by this
  double range_scale_m = 4.0;        ///< ranges entering the head are divided by this

  template <class V>
  void fields(V& v) {
    v("size_px", size_px, "square input image side [px]");
    v("rangers", rangers, "number of rangers (range features)");
    v("pressure_ports", pressure_ports, "number of pressure ports (PFEM input channels)");
    v("pressure_samples", pressure_samples, "pressure window length (PFEM sequence length)");
    v("pressure_period_s", pressure_period_s, "time between pressure window columns [s]");
    v("pressure_reduction", pressure_reduction,
      "decimate (latest sample per column) | average (mean over each column's period)");
    v("pressure_scale_pa", pressure_scale_pa, "relative pressures are divided by this [Pa]");
    v("range_scale_m", range_scale_m, "ranges entering the fusion head are divided by this [m]");
  }
};

/// One G-Ghost stage: a stride-2 base Block to `out_channels`, then `intrinsic_blocks` Blocks on
/// the intrinsic part, the cheap operation on the rest, the mix, and the concat.
struct GhostStageConfig {
  int out_channels = 24;
  int intrinsic_blocks = 1;
  int group_width = 8;

  template <class V>
  void fields(V& v) {
    v("out_channels", out_channels, "stage output channels C");
    v("intrinsic_blocks", intrinsic_blocks, "Blocks on the intrinsic channels");
    v("group_width", group_width, "group width of the base Block's 3x3 conv");
  }
};

/// OAFEM: stem, G-Ghost stages, the 1x1 conv of stage 5 and the head (NETWORK.md's table).
struct OafemConfig {
  int stem_channels = 16;
  std::vector<GhostStageConfig> stages = {{24, 1, 8}, {48, 3, 8}, {96, 3, 8}, {192, 5, 8}};
  double cheap_ratio = 0.5;                   ///< share of a stage's channels made cheaply
  double intrinsic_group_width_factor = 0.75; ///< intrinsic Blocks use floor(factor * group_width)
  bool end_block = false;                     ///< the reference's full-width Block closing a stage
  int conv5_channels = 512;
  int head_hidden_channels = 960;             ///< 1x1 conv with bias after the global pool
  int feature_channels = 256;                 ///< OAF width

  template <class V>
  void fields(V& v) {
    v("stem_channels", stem_channels, "3x3 stride-2 stem conv output channels");
    v("stages", stages, "G-Ghost stages, in order");
    v("cheap_ratio", cheap_ratio, "share of each stage's channels produced by the cheap operation");
    v("intrinsic_group_width_factor", intrinsic_group_width_factor,
      "intrinsic Blocks' group width = floor(factor * group_width)");
    v("end_block", end_block, "append the G-Ghost reference's full-width end Block to each stage");
    v("conv5_channels", conv5_channels, "stage 5: 1x1 conv output channels");
    v("head_hidden_channels", head_hidden_channels, "head: first 1x1 conv (with bias) after the pool");
    v("feature_channels", feature_channels, "head: output channels, the OAF width");
  }
};

/// How a stage divides its C channels: r intrinsic (a multiple of the intrinsic group width) and
/// c = C - r cheap, as the G-Ghost reference computes them.
struct GhostSplit {
  int intrinsic_group_width = 0;  ///< floor(factor * group_width)
  int intrinsic = 0;              ///< r = floor(C (1 - cheap_ratio) / gw') gw'
  int cheap = 0;                  ///< c = C - r
};
GhostSplit ghost_split(const GhostStageConfig& stage, const OafemConfig& oafem);

/// PFEM: Conv1d layers and the BiLSTM (or, for the cnn encoder, a pooled linear projection).
struct PfemConfig {
  std::vector<int> conv_channels = {32, 64, 128, 128};
  int kernel_size = 3;
  int lstm_hidden = 128;     ///< per direction; the PF is 2 x lstm_hidden
  int lstm_layers = 1;
  int cnn_feature_channels = 256;  ///< cnn encoder: PF width after global average pooling + linear

  template <class V>
  void fields(V& v) {
    v("conv_channels", conv_channels, "output channels of each Conv1d layer");
    v("kernel_size", kernel_size, "Conv1d kernel size (odd; stride 1, same padding)");
    v("lstm_hidden", lstm_hidden, "BiLSTM hidden size per direction");
    v("lstm_layers", lstm_layers, "BiLSTM layers");
    v("cnn_feature_channels", cnn_feature_channels, "cnn encoder: feature width after the pool");
  }
};

/// OAPFEM: 1x1 convs (with BN, ReLU) over the fused feature, then FC to 3 and a sigmoid. With late
/// fusion every branch has its own head of this shape.
struct HeadConfig {
  std::vector<int> channels = {256, 128};
  double dropout = 0.0;  ///< before the FC layer

  template <class V>
  void fields(V& v) {
    v("channels", channels, "output channels of each 1x1 conv of the fusion head");
    v("dropout", dropout, "dropout probability before the final FC layer");
  }
};

/// The whole network.
struct NetworkConfig {
  InputConfig input;
  ModalitySet modalities = ModalitySet::kAll;
  AcousticFeatures acoustic_features = AcousticFeatures::kHeatmap;
  PressureEncoder pressure_encoder = PressureEncoder::kCnnBilstm;
  Fusion fusion = Fusion::kFeature;
  OafmOptions oafm;
  OafemConfig oafem;
  PfemConfig pfem;
  HeadConfig head;

  bool uses_image() const { return modalities != ModalitySet::kPressure; }
  bool uses_acoustic() const { return modalities == ModalitySet::kOpticalAcoustic || modalities == ModalitySet::kAll; }
  bool uses_pressure() const { return modalities == ModalitySet::kPressure || modalities == ModalitySet::kAll; }
  bool uses_range_features() const { return uses_acoustic() && acoustic_features == AcousticFeatures::kHeatmapAndRanges; }
  /// 3 (RGB) or 4 (RGBA); 0 without the image branch.
  int image_channels() const { return uses_image() ? (uses_acoustic() ? 4 : 3) : 0; }
  /// Range features: a scaled range and a validity mask per ranger; 0 unless heatmap_and_ranges.
  int range_features() const { return uses_range_features() ? 2 * input.rangers : 0; }

  /// Reads a model config file, applying `overrides` ("dotted.key=value"); throws ConfigError
  /// listing every problem (unknown keys, wrong types, invalid values) at once.
  static NetworkConfig load(const std::string& path, const std::vector<std::string>& overrides = {});

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("input", input);
    v("modalities", modalities, "optical | optical_acoustic | pressure | optical_acoustic_pressure");
    v("acoustic_features", acoustic_features, "heatmap | heatmap_and_ranges");
    v("pressure_encoder", pressure_encoder, "cnn_bilstm | cnn (Baseline 1)");
    v("fusion", fusion, "feature | late (Baseline 2)");
    v("oafm", oafm);
    v("oafem", oafem);
    v("pfem", pfem);
    v("head", head);
  }
};

}  // namespace trifuse::learned

namespace trifuse::config {
template <>
struct EnumNames<learned::PressureReduction> {
  static std::vector<std::pair<learned::PressureReduction, const char*>> items() {
    return {{learned::PressureReduction::kDecimate, "decimate"}, {learned::PressureReduction::kAverage, "average"}};
  }
};
template <>
struct EnumNames<learned::ModalitySet> {
  static std::vector<std::pair<learned::ModalitySet, const char*>> items() {
    return {{learned::ModalitySet::kOptical, "optical"},
            {learned::ModalitySet::kOpticalAcoustic, "optical_acoustic"},
            {learned::ModalitySet::kPressure, "pressure"},
            {learned::ModalitySet::kAll, "optical_acoustic_pressure"}};
  }
};
template <>
struct EnumNames<learned::AcousticFeatures> {
  static std::vector<std::pair<learned::AcousticFeatures, const char*>> items() {
    return {{learned::AcousticFeatures::kHeatmap, "heatmap"},
            {learned::AcousticFeatures::kHeatmapAndRanges, "heatmap_and_ranges"}};
  }
};
template <>
struct EnumNames<learned::PressureEncoder> {
  static std::vector<std::pair<learned::PressureEncoder, const char*>> items() {
    return {{learned::PressureEncoder::kCnnBilstm, "cnn_bilstm"}, {learned::PressureEncoder::kCnn, "cnn"}};
  }
};
template <>
struct EnumNames<learned::Fusion> {
  static std::vector<std::pair<learned::Fusion, const char*>> items() {
    return {{learned::Fusion::kFeature, "feature"}, {learned::Fusion::kLate, "late"}};
  }
};
}  // namespace trifuse::config
