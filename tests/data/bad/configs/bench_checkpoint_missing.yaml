name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: learned_net
    name: net
    checkpoint: ../checkpoints/no_such_checkpoint.pt
