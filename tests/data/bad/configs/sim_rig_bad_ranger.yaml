seed: 7
rig:
  rangers:
    - name: a0
      half_angle_deg: 200
