# What the leader's heading is worth to the acoustic estimator on the near rows (docs/benchmark.md,
# "CRLB"): beside the defaults, three estimators that each know one heading (a single
# hypothesis: 45 deg for L, 0 for S, -45 for R). Each is read on the frames of its own action
# (conditions dir=L, dir=S, dir=R), so the three together are the estimator with the heading
# given by an oracle; acoustic_trilateration on the same conditions is the estimator as it is.
# The oracle's row: sqrt(sum over the actions of n rmse^2 / n) against sqrt(sum n crlb_m^2 / n)
# of the same three results.
#   trifuse bench configs/experiments/acoustic_heading_oracle.yaml   (about 15 s with the dataset cached)
name: acoustic_heading_oracle
seed: 1
datasets:
  quick:
    simulate: ../sim/quick.yaml
protocols:
  - type: paper
    split: random
  - type: unseen_locations
conditions: ["y070&beams>=3", "y090&beams>=3",
             "y070&beams>=3&dir=L", "y070&beams>=3&dir=S", "y070&beams>=3&dir=R",
             "y090&beams>=3&dir=L", "y090&beams>=3&dir=S", "y090&beams>=3&dir=R"]
estimators:
  - type: acoustic_trilateration
  - type: acoustic_trilateration
    name: acoustic_knows_L
    heading_hypotheses_deg: [45]
  - type: acoustic_trilateration
    name: acoustic_knows_S
    heading_hypotheses_deg: [0]
  - type: acoustic_trilateration
    name: acoustic_knows_R
    heading_hypotheses_deg: [-45]
