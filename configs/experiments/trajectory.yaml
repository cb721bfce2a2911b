# A moving leader (configs/sim/trajectory.yaml): fitted on the static quick grid, tested on the
# moving cases, each a sequence the harness starts with reset(). The kalman pipeline filters the
# covariance-weighted fusion over time.
name: trajectory
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
  moving: {simulate: ../sim/trajectory.yaml}
protocols:
  - {type: trajectory, dataset: quick, test_dataset: moving}
conditions: [all, near, far, "beams>=3", in_view]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
  - type: kalman
    name: fused_kalman
    member:
      type: covariance_weighted
      members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
