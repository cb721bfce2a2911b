# The paper's full recipe, for a machine with a GPU (or a very patient CPU): the paper-scale
# profile (126 cases, 800 frames each: 600 train + 200 test), 224x224 inputs, SGD with momentum,
# lr 0.1 divided by 10 every 30 epochs, 200 epochs, batch 64 (TrainOptions' defaults, set here
# explicitly). The CPU recipe is learned.yaml's. This build of LibTorch is CPU-only: on this
# 2-core machine one epoch of 75,600 samples takes about an hour.
name: paper_recipe
seed: 1
datasets:
  paper:
    simulate: ../sim/paper.yaml
protocols:
  - type: paper
    split: random
    train_fraction: 0.75
  - type: unseen_locations
conditions: [all, near, far, rows]
estimators:
  - type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    model_set: ["input.size_px=224"]
    fit_cache_dir: out/cache/fits
    train:
      epochs: 200
      batch_size: 64
      optimizer: sgd
      learning_rate: 0.1
      momentum: 0.9
      weight_decay: 0.0001
      schedule: step
      lr_step_epochs: 30
      lr_step_gamma: 0.1
      validation: frames
      seed: 1
