# The paper's tri-modal network in NETWORK.md's configuration (../../../shared/design/NETWORK.md):
# 1,733,083 parameters; 92,453,120 MACs (98,155,751 ptflops-style) at 224x224, 41,421,536 at 112.
# Check with: trifuse info --model configs/models/trimodal.yaml --input 224
# Every key is listed; a key left out keeps this same default.
input:
  size_px: 112                 # the CPU default; the paper used 224 (configs/experiments/paper_recipe.yaml)
  rangers: 4
  pressure_ports: 9
  pressure_samples: 64         # 64 samples, one every 0.5 s
  pressure_period_s: 0.5
  pressure_reduction: decimate # or average: the mean of each 0.5 s (an anti-alias filter)
  pressure_scale_pa: 100.0
  range_scale_m: 4.0
modalities: optical_acoustic_pressure
acoustic_features: heatmap
pressure_encoder: cnn_bilstm
fusion: feature
oafm:
  gamma_u: 4.0
  gamma_v: 4.0
  lower_m: 0.10
  upper_m: 3.30                # the end wall, 3.5 m ahead of the head, is filtered out
  eye: left
  rim_samples: 90
  acoustic_sampling: measured
  sampling_seed: 1
  min_valid_fraction: 0.5
oafem:
  stem_channels: 16
  stages:
    - {out_channels: 24, intrinsic_blocks: 1, group_width: 8}
    - {out_channels: 48, intrinsic_blocks: 3, group_width: 8}
    - {out_channels: 96, intrinsic_blocks: 3, group_width: 8}
    - {out_channels: 192, intrinsic_blocks: 5, group_width: 8}
  cheap_ratio: 0.5
  intrinsic_group_width_factor: 0.75
  end_block: false
  conv5_channels: 512
  head_hidden_channels: 960
  feature_channels: 256
pfem:
  conv_channels: [32, 64, 128, 128]
  kernel_size: 3
  lstm_hidden: 128
  lstm_layers: 1
  cnn_feature_channels: 256
head:
  channels: [256, 128]
  dropout: 0.0
