name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
estimators:
  - type: acoustic_trilateration
protocol:
  - type: paper
