# Generalization by training on more positions (issue 7): the tri-modal network trained on the
# simulator's offgrid variant (126 cases at random positions and headings jittered by 5 degrees,
# none on the grid) and tested on exactly the grid cases unseen_locations holds out
# (`test_locations: held_out`), so its scores sit beside generalization.yaml's. Same recipe as
# generalization.yaml's trimodal_net (lambda 1, 1, 1, as measured); the classical estimators fit on the same offgrid data.
#   trifuse bench configs/experiments/generalization_offgrid.yaml   (one training of about 8 min idle)
name: generalization_offgrid
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
  offgrid:
    simulate: ../sim/offgrid.yaml
protocols:
  - type: offgrid
    name: offgrid_to_held_out
    dataset: offgrid
    test_dataset: quick
    test_locations: held_out
conditions: [all, near, far, rows, wake, no_wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train:
      epochs: 8
      batch_size: 64
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.01
      schedule: one_cycle
      one_cycle_warmup: 0.25
      validation: frames
      validation_every: 10
      seed: 1
