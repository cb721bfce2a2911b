name: bad
datasets:
  quick:
    simulate: no_such_sim.yaml
protocols:
  - type: paper
estimators:
  - type: acoustic_trilateration
