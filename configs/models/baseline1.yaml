# The paper's Baseline 1: all three modalities, PFEM's CNN + BiLSTM replaced by a pure 1-D CNN
# (temporal average pool and a linear layer to pfem.cnn_feature_channels).
modalities: optical_acoustic_pressure
pressure_encoder: cnn
