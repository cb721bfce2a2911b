# Off the grid: fitted on the 42 grid locations of the quick profile, tested on 126 leaders drawn
# uniformly inside the grid's bounds (configs/sim/offgrid.yaml). Near is y < 1.3 m.
name: offgrid
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
  offgrid: {simulate: ../sim/offgrid.yaml}
protocols:
  - {type: offgrid, dataset: quick, test_dataset: offgrid}
conditions: [all, near, far, "beams>=3", in_view, wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: wake_fit
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
