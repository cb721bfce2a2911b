# A complex key (found by the rig fuzzer).
seed: 7
rig:
  ? [camera]
  : 1
