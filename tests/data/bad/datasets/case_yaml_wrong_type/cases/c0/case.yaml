# trifuse dataset case (docs/dataset-format.md)
id: c0
truth:
  x_m: left
  y_m: 0.7
  heading_rad: 0.7853981633974483
  direction: L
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
  thrust_n: [-0.5599999999999999, 0.7]
  faults:
    []
camera:
  index: frames.csv
  frames: 4
acoustic:
  file: acoustic.csv
  rows: 81
pressure:
  file: pressure.csv
  rows: 41
  still_rows: 10
