# The paper's Baseline 2: decision-level (late) fusion. The image and pressure branches each predict
# the three states with a head of head.channels; a learned softmax weight per state combines them.
modalities: optical_acoustic_pressure
fusion: late
