# Ablation: the paper's dual-modal network, OAFEM on the RGBA image, no pressure branch.
modalities: optical_acoustic
