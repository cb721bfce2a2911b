# Ablation: pressure only, PFEM (Conv1d layers + BiLSTM) and the fusion head.
modalities: pressure
