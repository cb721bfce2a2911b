# The acoustic estimator's search, step by step, on the quick profile (docs/estimators.md,
# acoustic_trilateration): each estimator below adds one stage to the one before it, so the
# per-row table shows what each buys and costs.
# - acoustic_body_seeds: the reference-point seeds and the sweep only, every echo the body's;
# - acoustic_posts: the first echo off the nearest surface and the two-post seeds (stop 20);
# - acoustic_alternatives: an echo's other body part as an association alternative (stop 21);
# - acoustic_body_post: the body-post seeds and the alternatives beside the cones (stop 22);
# - acoustic_trilateration (the defaults): the outlier cost of a consensus reading, 13 for 10
#   (stop 22). The stages before it keep the old outlier cost, so each gives its stop's rows.
#   trifuse bench configs/experiments/acoustic_search.yaml   (about 20 s with the dataset cached)
# The rows are the grid's, where three or more beams hear the leader; rmse_over_crlb and
# coverage95 per row are what issue 6 reads.
name: acoustic_search
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: [all, "beams>=3", "y070&beams>=3", "y090&beams>=3", "y170&beams>=3", "y190&beams>=3",
             "y290&beams>=3", "y310&beams>=3", "beams=2", "beams<=1"]
estimators:
  - type: acoustic_trilateration
    name: acoustic_body_seeds
    first_echo_nearest: false
    post_seeds: false
    association_alternatives: none
    mixed_post_seeds: false
    outlier_cost: 10
  - type: acoustic_trilateration
    name: acoustic_posts
    association_alternatives: none
    mixed_post_seeds: false
    outlier_cost: 10
  - type: acoustic_trilateration
    name: acoustic_alternatives
    mixed_post_seeds: false
    alternative_cone_slack_deg: 0
    outlier_cost: 10
  - type: acoustic_trilateration
    name: acoustic_body_post
    outlier_cost: 10
  - type: acoustic_trilateration
