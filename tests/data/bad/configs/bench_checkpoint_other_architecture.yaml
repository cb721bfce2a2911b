# A sound checkpoint of the tiny fuzz architecture, named by a learned_net of NETWORK.md's.
name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: learned_net
    name: net
    checkpoint: ../checkpoints/tiny_ok_finished.pt
