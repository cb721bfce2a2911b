# trifuse dataset case (docs/dataset-format.md)
id: x160_y310_R
truth:
  x_m: 1.6
  y_m: 3.1
  heading_rad: -0.7853981633974483
  direction: R
environment:
  variant: paper
  water: pool
  temperature_c: 20.0
  sound_speed_mps: 1482.0
  current_mps: 0.0
  head_heave_amplitude_m: 0.0
  still_water_s: 30.0
  propellers_start_s: 30.0
  moving_leader: false
  thrust_n: [0.7, -0.5599999999999999]
  faults:
    []
camera:
  index: frames.csv
  frames: 40
acoustic:
  file: acoustic.csv
  rows: 1704
pressure:
  file: pressure.csv
  rows: 726
  still_rows: 300
