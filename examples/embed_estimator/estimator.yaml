# The estimator an embedding program builds: any registered type, with its options, exactly as
# in an experiment's `estimators:` list. This one falls back from the camera to the rangers.
# An estimator saved by `trifuse fit` is named as {file: path/to/estimator.yaml} (relative to
# this file), with fit_fraction: 0: it keeps the calibration it was saved with.
estimator:
  type: gated
  name: camera_then_rangers
  members:
    - type: stereo_triangulation
    - type: acoustic_trilateration
# Fit (calibrate) on the first frames of every case of the dataset before streaming the rest.
fit_fraction: 0.5
