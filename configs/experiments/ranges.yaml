# Beyond the paper (issue 7): what `acoustic_features: heatmap_and_ranges` changes. The heatmap
# keeps where the beams point but almost none of the range (at 2.4 m against 2.6 m the cone's
# cross-section projects to nearly the same blob), while the echo itself is good to millimetres.
# trimodal_ranges_net's fusion head also receives the valid ranges and their masks. Both networks
# are trained with learned.yaml's CPU recipe as it was when they were measured (loss weights
# lambda 1, 1, 1). Compare p_y above all on the far rows (report.md, per-row tables).
name: ranges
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
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: trimodal_ranges_net
    model: ../models/trimodal_ranges.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
