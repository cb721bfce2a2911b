# The longer CPU recipe (issue 7): the tri-modal network alone, 40 epochs of batch 32 of AdamW
# with a one-cycle schedule at 112 px with light augmentation, spurious echoes and dropped
# readings behind the heatmap, and the position's loss weighted 4x against the direction's, under
# the paper's random split and unseen locations. Under paper: p_x 0.0102, p_y 0.0076, direction
# 1.000 (docs/estimators.md). About 45 minutes of training per protocol on this 2-core machine (trifuse train
# shows the epochs: `trifuse train configs/experiments/learned_long.yaml --protocol paper --out
# out/train/long`); the trained checkpoints are cached in out/cache/fits.
name: learned_long
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, near, far, rows]
estimators:
  - type: learned_net
    name: trimodal_net_long
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train:
      epochs: 40
      batch_size: 32          # p_x 0.0196 where batch 64 gave 0.0209, p_y 0.0209 both (docs/estimators.md)
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.01
      schedule: one_cycle
      one_cycle_warmup: 0.25
      lambda: [4.0, 4.0, 1.0]   # as learned.yaml's recipe (docs/estimators.md, "Loss weights")
      validation: frames
      validation_every: 10
      seed: 1
      augment:
        brightness: 0.1
        contrast: 0.1
        image_noise_sd: 0.01
        range_jitter_m: 0.005
        pressure_noise_pa: 1.0
        # A ranger's isolated outlier ping put 8 of 1260 test frames 0.4-1.3 m off in y; with
        # these the network learns to doubt an echo: p_y 0.0209 -> 0.0076 (docs/estimators.md).
        range_outlier_probability: 0.05
        range_dropout_probability: 0.05
