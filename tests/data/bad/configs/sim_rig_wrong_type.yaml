seed: 7
rig:
  rangers: 4
