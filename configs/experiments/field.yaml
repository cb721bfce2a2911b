# The paper's river test (configs/sim/field.yaml: river water, a 0.3 m/s current, 15 C water, a
# heaving head): trained and tested there (the paper's split), and cross-domain: fitted in the
# pool, tested in the river.
name: field
seed: 1
datasets:
  quick: {simulate: ../sim/quick.yaml}
  river: {simulate: ../sim/field.yaml}
protocols:
  - {type: field, dataset: river}
  - {type: pool_to_river, dataset: quick, test_dataset: river}
conditions: [all, near, far, rows, in_view, "beams>=3", wake]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: wake_fit
  - type: covariance_weighted
    name: fused_covariance_weighted
    members: [{type: stereo_triangulation}, {type: acoustic_trilateration}, {type: wake_fit}]
