name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: acoustic_trilateration
    max_age_sec: 0.5
