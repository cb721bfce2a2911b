# An acoustic estimator as trifuse fit saves one, hand-edited: three range bands need three
# covariance scales and heading temperatures, and the rig has four rangers.
type: acoustic_trilateration
name: acoustic_trilateration
calibrate: false
calibration:
  ranger_bias_m: [0.0, 0.0, 0.0]
  aspect_offset_m: [0.0]
  covariance_scale: [1.0, 1.0]
  heading_temperature: [2.0, 2.0, 2.0]
