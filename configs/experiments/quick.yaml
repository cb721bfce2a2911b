# The main job (scripts/run.sh): on the quick profile, the three classical estimators, the
# paper's tri-modal network and fusion pipelines over all four, under the paper's random split
# and unseen locations. The network is trained in fit() with learned.yaml's CPU recipe; its
# checkpoint is cached by content key in out/cache/fits, so the fusion pipelines (whose member
# is the same network on the same data) load it instead of training again, and so does a rerun.
# `trifuse bench configs/experiments/quick.yaml --print-config` shows every key.
name: quick
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, near, far, rows, "beams>=3", in_view, out_of_view, wake, no_wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: wake_fit
  - &trimodal
    type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    range_consensus: true       # the heatmap reads each ranger's consensus of its last 3 pings (range_consensus.yaml)
    train:
      epochs: 8
      batch_size: 64
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.01
      schedule: one_cycle
      one_cycle_warmup: 0.25
      lambda: [4.0, 4.0, 1.0]   # position weighted 4x against d (docs/estimators.md, "Loss weights")
      validation: frames
      validation_every: 10
      seed: 1
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [*trimodal, {type: acoustic_trilateration}, {type: stereo_triangulation}, {type: wake_fit}]
  - type: gated
    name: fused_gated
    members: [*trimodal, {type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
