seed: 7
rig:
  pressure_ports:
    - name: p0
      facing: [0, 1, 0]
