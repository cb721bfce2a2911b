# The classical baselines on the quick profile (issue 6): acoustic trilateration, stereo
# triangulation and wake fitting, under the paper's random split and unseen locations.
# `trifuse bench configs/experiments/geometric.yaml --print-config` shows every key.
name: geometric
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml      # simulated on demand, cached by content hash in cache_dir
protocols:
  - type: paper                      # the paper's random 3:1 split of every case's frames
    split: random
  - type: unseen_locations           # every third location (diagonal pattern) held out
conditions: [all, near, far, rows, "beams>=3", "beams=2", "beams<=1", in_view, out_of_view,
             "y<=1.9&in_view", wake, no_wake, "y>=1.7"]
estimators:
  - type: acoustic_trilateration
  - type: stereo_triangulation
  - type: wake_fit
