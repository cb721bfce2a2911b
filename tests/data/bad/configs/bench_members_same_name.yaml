name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: covariance_weighted
    members:
      - type: acoustic_trilateration
      - type: acoustic_trilateration
        loss: huber
