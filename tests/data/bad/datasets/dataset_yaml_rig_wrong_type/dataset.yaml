# trifuse dataset (docs/dataset-format.md)
format: trifuse.dataset/1
created_by: trifuse 0.1.0 (35d3cef)
seed: 7
generator: ~
rig:
  T_world_head:
    translation_m: [1.0, 0.5, 0.25]
    rpy_deg: [0.0, 0.0, 0.0]
  camera:
    intrinsics:
      width_px: wide
      height_px: 240
      fx_px: 213.28000000000006
      fy_px: 213.28000000000006
      cx_px: 159.5
      cy_px: 119.5
      distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_head_left:
      translation_m: [-0.03, 0.0, 0.07]
      rpy_deg: [0.0, 0.0, 0.0]
    T_head_right:
      translation_m: [0.03, 0.0, 0.07]
      rpy_deg: [0.0, 0.0, 0.0]
    frame_rate_hz: 4.0
  rangers:
    - name: a0
      position_head_m: [-0.09, 0.0, -0.07]
      yaw_deg: -15.0
      pitch_deg: 0.0
      half_angle_deg: 18.0
      min_range_m: 0.1
      max_range_m: 5.0
      rate_hz: 10.0
      slot_offset_s: 0.0
    - name: a1
      position_head_m: [-0.03, 0.0, -0.07]
      yaw_deg: -5.0
      pitch_deg: 0.0
      half_angle_deg: 18.0
      min_range_m: 0.1
      max_range_m: 5.0
      rate_hz: 10.0
      slot_offset_s: 0.025
    - name: a2
      position_head_m: [0.03, 0.0, -0.07]
      yaw_deg: 5.0
      pitch_deg: 0.0
      half_angle_deg: 18.0
      min_range_m: 0.1
      max_range_m: 5.0
      rate_hz: 10.0
      slot_offset_s: 0.05
    - name: a3
      position_head_m: [0.09, 0.0, -0.07]
      yaw_deg: 15.0
      pitch_deg: 0.0
      half_angle_deg: 18.0
      min_range_m: 0.1
      max_range_m: 5.0
      rate_hz: 10.0
      slot_offset_s: 0.07500000000000001
  pressure_ports:
    - name: p0
      position_head_m: [-0.03, 0.0, 0.03]
      facing_head: [0.0, 1.0, 0.0]
    - name: p1
      position_head_m: [0.0, 0.0, 0.03]
      facing_head: [0.0, 1.0, 0.0]
    - name: p2
      position_head_m: [0.03, 0.0, 0.03]
      facing_head: [0.0, 1.0, 0.0]
    - name: p3
      position_head_m: [-0.03, 0.0, 0.0]
      facing_head: [0.0, 1.0, 0.0]
    - name: p4
      position_head_m: [0.0, 0.0, 0.0]
      facing_head: [0.0, 1.0, 0.0]
    - name: p5
      position_head_m: [0.03, 0.0, 0.0]
      facing_head: [0.0, 1.0, 0.0]
    - name: p6
      position_head_m: [-0.03, 0.0, -0.03]
      facing_head: [0.0, 1.0, 0.0]
    - name: p7
      position_head_m: [0.0, 0.0, -0.03]
      facing_head: [0.0, 1.0, 0.0]
    - name: p8
      position_head_m: [0.03, 0.0, -0.03]
      facing_head: [0.0, 1.0, 0.0]
  pressure_rate_hz: 10.0
images:
  format: jpeg
  jpeg_quality: 90
cases:
  - c0
