# A sound experiment, for the --set entries of manifest.yaml.
name: ok
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: acoustic_trilateration
