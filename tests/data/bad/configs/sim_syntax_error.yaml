seed: 7
camera:
  width_px: [64, 
  height_px: 48
