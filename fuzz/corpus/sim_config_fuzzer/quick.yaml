# The quick profile: all 126 cases of the paper's grid (42 locations x L/S/R), 40 stereo frames
# each at 320x240, 30 s of still water then the propellers run. Generates in about a minute on
# a 2-core machine. Every key not given here takes its documented default (docs/simulator.md);
# `trifuse simulate configs/sim/quick.yaml --print-config` shows all of them.
seed: 7
variant: paper
timeline:
  still_water_s: 30
  camera_start_after_run_s: 32   # the first frame has a full 32 s pressure window behind it
  frames_per_case: 40
camera:
  width_px: 320
  height_px: 240
output:
  image_format: jpeg
  jpeg_quality: 90
