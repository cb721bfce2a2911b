# A moving leader: each case starts at a grid pose and moves at 1 cm/s once the propellers
# start, turning left or right at 1.5 deg/s for L and R, with a slow heading wander; truth.csv
# records the pose at every frame. For temporal fusion.
seed: 13
variant: trajectory
trajectory:
  speed_mps: 0.01
  turn_rate_deg_s: 1.5
  wander_deg: 10
  wander_period_s: 40
timeline:
  frames_per_case: 40
camera:
  width_px: 320
  height_px: 240
