# The paper's field test in the Qinghe River: 6 locations x 3 orientations, river water (black-
# disc visibility about 1 m, non-uniform turbidity, forward scatter), a 0.3 m/s current along -y,
# 15 C water (the rangers' time of flight is converted with 1482 m/s, so ranges read 1 % long),
# a heaving head, and the river's noisier ranging. The channel is modelled with the pool's
# geometry stretched far ahead (no end wall in range) and 0.65 m of water [S: paper].
seed: 19
variant: field
pool:
  size_x_m: 2.0
  size_y_m: 30.0
  wall_height_m: 1.0
  water_depth_m: 0.65
rig:
  T_world_head:
    translation_m: [1.0, 0.5, 0.40]   # 0.25 m below the surface, as in the pool
water:
  preset: river
  temperature_c: 15
  current_mps: 0.3
acoustic:
  preset: river    # sigma 10 mm + 0.3 % of range, 10 % outliers and 10 % dropouts
timeline:
  frames_per_case: 40
camera:
  width_px: 320
  height_px: 240
