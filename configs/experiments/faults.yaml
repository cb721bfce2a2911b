# Sensor faults (configs/sim/faults.yaml: a ranger dies, the camera blacks out and freezes, a
# port sticks, another saturates): fitted on the clean quick data (the paper's split), tested on
# the same cases' test frames with the faults injected. Does a fused pipeline stay valid while
# each single estimator's valid share drops?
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
  - type: gated
    name: fused_gated
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
