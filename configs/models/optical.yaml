# Ablation: optical only (OAFEM on RGB, no acoustic channel, no pressure branch). The other keys
# are trimodal.yaml's defaults; `trifuse info --model configs/models/optical.yaml` prints its cost.
modalities: optical
