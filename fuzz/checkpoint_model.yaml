# A tiny architecture for checkpoint_fuzzer: every module of the tri-modal network, with widths
# small enough that a whole checkpoint (weights, best weights, optimizer state, metadata) is a
# few tens of kilobytes, a size libFuzzer mutates well. fuzz/checkpoint_seeds.cpp trains it for
# the seed corpus (fuzz/corpus/checkpoint_fuzzer/).
input:
  size_px: 32
  pressure_samples: 16
modalities: optical_acoustic_pressure
acoustic_features: heatmap_and_ranges
pressure_encoder: cnn_bilstm
fusion: feature
oafem:
  stem_channels: 4
  stages:
    - {out_channels: 8, intrinsic_blocks: 1, group_width: 4}
  conv5_channels: 8
  head_hidden_channels: 8
  feature_channels: 8
pfem:
  conv_channels: [4, 4, 4, 4]
  lstm_hidden: 4
  cnn_feature_channels: 8
head:
  channels: [8, 8]
  dropout: 0.1
