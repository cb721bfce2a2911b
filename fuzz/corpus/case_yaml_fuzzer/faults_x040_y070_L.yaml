# trifuse dataset case (docs/dataset-format.md)
id: x040_y070_L
truth:
  x_m: 0.4
  y_m: 0.7
  heading_rad: 0.7853981633974483
  direction: L
environment:
  variant: faults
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
    - kind: dead_ranger
      sensor: 1
      start_s: 66.0
      end_s: .inf
      cases:
        []
    - kind: camera_black
      sensor: 0
      start_s: 64.0
      end_s: 65.5
      cases:
        []
    - kind: camera_frozen
      sensor: 0
      start_s: 69.0
      end_s: 71.0
      cases:
        []
    - kind: pressure_stuck
      sensor: 4
      start_s: 50.0
      end_s: .inf
      cases:
        []
    - kind: pressure_saturated
      sensor: 8
      start_s: 67.0
      end_s: .inf
      cases:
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
