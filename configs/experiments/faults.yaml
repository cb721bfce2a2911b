# Sensor faults (configs/sim/faults.yaml: a ranger dies, the camera blacks out and freezes, a
# port sticks, another saturates): fitted on the clean quick data (the paper's split), tested on
# the same cases' test frames with the faults injected. Does a fused pipeline stay valid while
# each single estimator's valid share drops?
#
# Each estimator refuses what its broken sensor feeds it (wake_fit and the networks: a stuck or
# saturated port; the networks: a black or frozen image). The tri-modal network needs the
# pressure ports, so once the centre port sticks it is out; the optical+acoustic network carries
# on while the camera lives. The kalman pipeline predicts through the camera's 1.5-2 s outages
# (timeouts longer than that) where no member answers.
name: faults
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
  faults: {simulate: ../sim/faults.yaml}
protocols:
  - {type: paper, dataset: quick}
  - {type: faults, dataset: quick, test_dataset: faults}
conditions: [all, near, far, "beams>=3", in_view, wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: wake_fit
  - &trimodal
    type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: &cpu_recipe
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
  - &optical_acoustic
    type: learned_net
    name: optical_acoustic_net
    model: ../models/optical_acoustic.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
  - &cw
    type: covariance_weighted
    name: fused_covariance_weighted
    members: [*trimodal, *optical_acoustic, {type: acoustic_trilateration}, {type: stereo_triangulation},
              {type: wake_fit}]
  - type: gated
    name: fused_gated
    members: [*trimodal, *optical_acoustic, {type: acoustic_trilateration}, {type: stereo_triangulation},
              {type: wake_fit}]
  - type: kalman
    name: fused_kalman
    member: *cw
    timeouts: {camera_s: 3.0, acoustic_s: 3.0, pressure_s: 3.0}
