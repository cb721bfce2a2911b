# Sensor faults on the paper grid, for robustness tests. Case time: still water 0-30 s, the
# propellers start at 30 s, frames from 62 s to 72 s (40 frames at 4 fps).
seed: 17
variant: faults
timeline:
  frames_per_case: 40
camera:
  width_px: 320
  height_px: 240
faults:
  - {kind: dead_ranger, sensor: 1, start_s: 66}          # ranger a1 dies mid-sequence
  - {kind: camera_black, start_s: 64, end_s: 65.5}       # the lens is covered for 1.5 s
  - {kind: camera_frozen, start_s: 69, end_s: 71}        # the driver repeats its last frame
  - {kind: pressure_stuck, sensor: 4, start_s: 50}       # the centre port sticks
  - {kind: pressure_saturated, sensor: 8, start_s: 67}   # a port reads full scale
