# A checkpoint of a run stopped after one of three epochs: for --resume, not for estimating.
name: bad
datasets:
  quick:
    simulate: ../../../../configs/sim/quick.yaml
protocols:
  - type: paper
estimators:
  - type: learned_net
    name: net
    model: ../../../../fuzz/checkpoint_model.yaml
    checkpoint: ../checkpoints/stopped_ok_run.pt
