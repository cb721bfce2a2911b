# A moving leader (configs/sim/trajectory.yaml): fitted on the static quick grid, tested on the
# moving cases, each a sequence the harness starts with reset(). The kalman pipeline filters the
# covariance-weighted fusion over time, learning a scale of its member's covariance from the
# innovations (adaptive_noise) and carrying the member's persistent error, measured on the static
# training cases, as a bias (error_correlation; not rerun since it came). Mind docs/benchmark.md ("Trajectory"): by the first test frame
# most of these leaders have turned beyond the +-45 deg the estimators know, 57 % of the frames
# face the follower, and every member is biased there.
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
    adaptive_noise: {window: 20}
    member:
      type: covariance_weighted
      members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
