# Generalization of the tri-modal network to locations it was not trained at (issue 7): the
# default CPU recipe against one change at a time, under unseen_locations, beside the classical
# estimators (which have no training locations to overfit) and a fusion pipeline over the
# network calibrated on held-out locations.
#   trimodal_net          learned.yaml's recipe as measured here, before its loss weights
#                         (lambda 1, 1, 1): validation on frames
#   trimodal_val_loc      validation on whole held-out locations, early stopping (patience 2)
#                         keeping the best epoch; the covariance is calibrated there too, so it
#                         says what the network's error is at a location it has not seen
#   trimodal_augment      geometry-keeping augmentation (photometric jitter, pixel noise, blur,
#                         turbidity, range jitter behind the heatmap, pressure noise)
#   trimodal_wd           weight decay 0.05 instead of 0.01
# (No YAML merge keys: yaml-cpp reads `<<` as a plain key, so each recipe is spelled out.)
# `trifuse bench configs/experiments/generalization.yaml` (about 4 trainings of 6 min each on
# the idle 2-core machine).
name: generalization
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: unseen_locations
conditions: [all, near, far, rows, wake, no_wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - &trimodal
    type: learned_net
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
  - &val_loc
    type: learned_net
    name: trimodal_val_loc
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
      validation: locations
      validation_fraction: 0.15
      early_stopping_patience: 2
      seed: 1
  - type: learned_net
    name: trimodal_augment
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
      augment:
        brightness: 0.2
        contrast: 0.2
        image_noise_sd: 0.02
        blur_probability: 0.3
        turbidity: 0.3
        range_jitter_m: 0.01
        pressure_noise_pa: 3.0
  - type: learned_net
    name: trimodal_wd
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train:
      epochs: 8
      batch_size: 64
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.05
      schedule: one_cycle
      one_cycle_warmup: 0.25
      validation: frames
      validation_every: 10
      seed: 1
  - type: covariance_weighted
    name: fused_cw_val_loc
    members: [*val_loc, {type: acoustic_trilateration}, {type: stereo_triangulation}]
