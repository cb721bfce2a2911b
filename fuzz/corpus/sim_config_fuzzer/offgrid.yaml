# Off-grid positions: 126 leaders drawn uniformly inside the grid's bounds (x 0.4-1.6 m,
# y 0.7-3.1 m), actions cycling L/S/R, headings jittered by up to 5 deg. Tests whether an
# estimator generalizes beyond the 42 points it was trained on.
seed: 11
variant: offgrid
cases:
  offgrid_count: 126
  offgrid_heading_jitter_deg: 5
timeline:
  frames_per_case: 40
camera:
  width_px: 320
  height_px: 240
