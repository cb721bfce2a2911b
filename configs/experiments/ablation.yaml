# The paper's ablation and comparison tables (issue 8): pressure only, optical only,
# optical+acoustic, tri-modal, Baseline 1 (pure-CNN pressure encoder) and Baseline 2 (late
# fusion), each trained with 3 seeds (weights, batch order, augmentation: `train.seed`) under the
# paper's random split and unseen locations, on the quick profile with learned.yaml's CPU recipe as it
# was before its loss weights (lambda 1, 1, 1: the weights these 36 networks were trained with).
# report.md's "Spread over seeds" section gives mean +- SD over the seeds and judges the paper's
# orderings (below) against that spread. 36 trainings: about 3 hours on this 2-core machine;
# trained checkpoints are cached in out/cache/fits, so an interrupted run loses at most the
# network in training.
name: ablation
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, near, far]
report:
  ordering_condition: near
  orderings:
    - [trimodal_net, optical_acoustic_net, optical_net]
    - [trimodal_net, baseline2_net, baseline1_net]
  # Why the reversed orderings are reversed, as measured at seeds 1-3 (issue 8; docs/estimators.md).
  notes:
    - "paper, Baseline 2 <= Baseline 1 reversed (0.165 vs 0.101 m near): under the random split a case's test frames share their 32 s pressure window with its training frames, and Baseline 1's CNN pools that per-case signature at least as well as the BiLSTM does."
    - "unseen_locations, tri-modal <= optical+acoustic and <= Baseline 2 reversed (0.580 vs 0.496 and 0.508 m near): the pressure branch does not transfer to unseen positions (pressure_net near: 0.214 m under paper, 1.352 m here) and the tri-modal head fuses its features; every network is near chance in direction here (0.19-0.33), while acoustic_trilateration alone reaches 0.126 m near."
estimators:
  - type: learned_net
    name: trimodal_net_s1
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: trimodal_net_s2
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: trimodal_net_s3
    model: ../models/trimodal.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
  - type: learned_net
    name: optical_net_s1
    model: ../models/optical.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: optical_net_s2
    model: ../models/optical.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: optical_net_s3
    model: ../models/optical.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
  - type: learned_net
    name: optical_acoustic_net_s1
    model: ../models/optical_acoustic.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: optical_acoustic_net_s2
    model: ../models/optical_acoustic.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: optical_acoustic_net_s3
    model: ../models/optical_acoustic.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
  - type: learned_net
    name: pressure_net_s1
    model: ../models/pressure.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: pressure_net_s2
    model: ../models/pressure.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: pressure_net_s3
    model: ../models/pressure.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
  - type: learned_net
    name: baseline1_net_s1
    model: ../models/baseline1.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: baseline1_net_s2
    model: ../models/baseline1.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: baseline1_net_s3
    model: ../models/baseline1.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
  - type: learned_net
    name: baseline2_net_s1
    model: ../models/baseline2.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 1}
  - type: learned_net
    name: baseline2_net_s2
    model: ../models/baseline2.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 2}
  - type: learned_net
    name: baseline2_net_s3
    model: ../models/baseline2.yaml
    fit_cache_dir: out/cache/fits
    train: {epochs: 8, batch_size: 64, optimizer: adamw, learning_rate: 0.002, weight_decay: 0.01,
            schedule: one_cycle, one_cycle_warmup: 0.25, validation: frames, validation_every: 10, seed: 3}
