# Beyond the paper: the tri-modal network whose fusion head also receives the valid ranges
# (divided by input.range_scale_m, 0 when filtered out) and their masks, 2 x 4 values.
modalities: optical_acoustic_pressure
acoustic_features: heatmap_and_ranges
