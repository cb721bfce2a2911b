# Moving leaders (configs/sim/trajectory.yaml), each case a sequence the harness starts with
# reset(), under two protocols that test the same cases (the locations unseen_locations holds
# out):
# - `trajectory`: fitted on the moving cases at the other locations, so the estimators and the
#   kalman's calibration see moving, turning leaders;
# - `trajectory_from_grid`: fitted on the static quick grid, a domain shift: by the first test
#   frame most of these leaders have turned beyond the +-45 deg the estimators know, 57 % of the
#   frames face the follower, and every member is biased there (docs/benchmark.md, "Trajectory").
# The kalman pipeline filters the covariance-weighted fusion over time, learning a scale of its
# member's covariance from the innovations (adaptive_noise) and scaling its own covariance so that
# 95 % of the training sequences' estimates are covered (coverage_calibration, measured in fit()).
# `fused_kalman_bias` also carries the member's persistent error as a bias (error_correlation,
# measured in fit() on the training sequences).
name: trajectory
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
  moving: {simulate: ../sim/trajectory.yaml}
protocols:
  - {type: trajectory, dataset: moving, test_dataset: moving, test_locations: held_out}
  - {type: trajectory, name: trajectory_from_grid, dataset: quick, test_dataset: moving, test_locations: held_out}
conditions: [all, near, far, "beams>=3", in_view]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
  - type: kalman
    name: fused_kalman
    adaptive_noise: {window: 20}
    member:
      type: covariance_weighted
      members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
  - type: kalman
    name: fused_kalman_bias
    adaptive_noise: {window: 20}
    error_correlation: {calibrate: true}
    member:
      type: covariance_weighted
      members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
