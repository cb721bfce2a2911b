# stereo_triangulation options for the river profile (configs/sim/field.yaml): the channel is
# 2 m wide, 30 m long, 0.65 m deep with 1 m banks. Everything else keeps its default; the
# leader's depth is taken from the rig (the head's depth, as in the pool).
foreground:
  environment:
    pool: {size_x_m: 2.0, size_y_m: 30.0, wall_height_m: 1.0, water_depth_m: 0.65}
