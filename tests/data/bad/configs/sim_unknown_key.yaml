# A misspelt key: widht_px.
seed: 7
camera:
  widht_px: 64
