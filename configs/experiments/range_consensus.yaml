# The tri-modal network with each ranger's consensus of its last three pings behind the heatmap
# (range_consensus) against its latest ping, learned.yaml's 9-epoch CPU recipe, both protocols.
name: range_consensus
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, near, far, rows, wake, no_wake]
estimators:
  - type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: &cpu_recipe
      epochs: 9
      batch_size: 32
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.01
      schedule: one_cycle
      one_cycle_warmup: 0.25
      lambda: [4.0, 4.0, 1.0]
      validation: frames
      validation_every: 10
      seed: 1
  - type: learned_net
    name: trimodal_net_consensus
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    range_consensus: true
    train: *cpu_recipe
