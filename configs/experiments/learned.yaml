# The paper's ablation on the quick profile (issue 7): the tri-modal network and its five
# variants, each trained in fit() on the training split with the CPU recipe below, under the
# paper's random split and unseen locations. Trained checkpoints are cached by content key in
# out/cache/fits, so a rerun (or a fusion pipeline naming the same network) loads instead of
# training. `trifuse bench configs/experiments/learned.yaml --print-config` shows every key.
#
# The recipe: AdamW with a one-cycle schedule (the paper's SGD/step recipe is TrainOptions'
# default, used by paper_recipe.yaml); 112 px; 9 epochs of batch 32; the position's loss
# weighted 4x against the direction's; frames held out for validation and calibration.
# ablation.yaml keeps the weights at 1 and 8 epochs of batch 64, with which its 36 networks were
# trained; quick.yaml (the main job) keeps 8 epochs of batch 64, for its time.
name: learned
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, near, far, rows, wake, no_wake]
estimators:
  - type: learned_net
    name: trimodal_net
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: &cpu_recipe
      epochs: 9
      batch_size: 32          # 9 epochs of batch 32: p_y 0.0313 where 8 of 64 gave 0.0343 (docs/estimators.md)
      optimizer: adamw
      learning_rate: 0.002
      weight_decay: 0.01
      schedule: one_cycle
      one_cycle_warmup: 0.25
      lambda: [4.0, 4.0, 1.0]   # position weighted 4x against d (docs/estimators.md, "Loss weights")
      validation: frames
      validation_every: 10
      seed: 1
  - type: learned_net
    name: optical_net
    model: ../models/optical.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
  - type: learned_net
    name: optical_acoustic_net
    model: ../models/optical_acoustic.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
  - type: learned_net
    name: pressure_net
    model: ../models/pressure.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
  - type: learned_net
    name: baseline1_net
    model: ../models/baseline1.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
  - type: learned_net
    name: baseline2_net
    model: ../models/baseline2.yaml
    fit_cache_dir: out/cache/fits
    train: *cpu_recipe
