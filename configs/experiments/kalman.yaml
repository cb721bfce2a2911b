# The kalman pipeline on static leaders (quick profile, unseen_locations, 10 test frames a case):
# does filtering over time keep its covariance honest when the member's errors repeat frame after
# frame? `fused_kalman` is the default filter: it takes the member's errors as white and fit()
# scales its covariance to cover 95 % of the training sequences' estimates
# (coverage_calibration); `fused_kalman_bias` also measures the member's persistent share on the
# training sequences and carries it as a bias (error_correlation; docs/estimators.md, "kalman").
#   trifuse bench configs/experiments/kalman.yaml   (each kalman's fit runs its member once over the training split)
name: kalman
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
protocols:
  - {type: unseen_locations}
conditions: [all, near, far]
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
  - type: kalman
    name: fused_kalman_bias
    error_correlation: {calibrate: true}
    member:
      type: covariance_weighted
      members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
