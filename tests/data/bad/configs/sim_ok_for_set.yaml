seed: 7
camera:
  width_px: 64
