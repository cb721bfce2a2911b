# A checkpoint whose weight record archive/data/82 has 16 flipped bytes (LibTorch alone loads it).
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
    checkpoint: ../checkpoints/corrupt_weights.pt
