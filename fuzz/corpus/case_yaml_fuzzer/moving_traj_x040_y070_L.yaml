# trifuse dataset case (docs/dataset-format.md)
id: traj_x040_y070_L
truth:
  x_m: 0.4
  y_m: 0.7
  heading_rad: 0.7853981633974483
  direction: L
environment:
  variant: trajectory
  water: pool
  temperature_c: 20.0
  sound_speed_mps: 1482.0
  current_mps: 0.0
  head_heave_amplitude_m: 0.0
  still_water_s: 30.0
  propellers_start_s: 30.0
  moving_leader: true
  thrust_n: [-0.5599999999999999, 0.7]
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
truth_series:
  file: truth.csv
  rows: 40
