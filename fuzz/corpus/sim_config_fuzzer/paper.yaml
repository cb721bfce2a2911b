# The paper-scale profile: 126 cases, 800 stereo frames each (the paper's 600 train + 200 test
# images per case) at 640x480. Large: about 200k JPEG images; see docs/simulator.md for timing.
seed: 7
variant: paper
timeline:
  still_water_s: 30
  camera_start_after_run_s: 32
  frames_per_case: 800
camera:
  width_px: 640
  height_px: 480
output:
  image_format: jpeg
  jpeg_quality: 90
