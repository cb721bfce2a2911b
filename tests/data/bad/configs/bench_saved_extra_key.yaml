name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - {file: saved_bad_calibration.yaml, loss: huber}
