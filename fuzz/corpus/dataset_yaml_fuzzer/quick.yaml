# trifuse dataset (docs/dataset-format.md)
format: trifuse.dataset/1
created_by: trifuse 0.1.0 (35d3cef)
seed: 7
generator:
  seed: 7
  variant: paper
  rig:
    T_world_head:
      translation_m: [1.0, 0.5, 0.25]
      rpy_deg: [0.0, 0.0, 0.0]
    camera:
      intrinsics:
        width_px: 320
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
  pool:
    size_x_m: 2.0
    size_y_m: 4.0
    wall_height_m: 0.7
    water_depth_m: 0.5
  target:
    hull_radius_m: 0.055
    hull_length_m: 0.3
    hull_gap_m: 0.01
    thruster_spacing_m: 0.1
    thruster_radius_m: 0.019
    thruster_length_m: 0.055
    propeller_diameter_m: 0.045
    frame_half_width_m: 0.15
    frame_bar_m: 0.02
    frame_post_s_m: 0.16
    frame_top_above_surface_m: 0.1
  propulsion:
    full_thrust_n: 0.7
    reverse_efficiency: 0.8
    full_spin_hz: 60.0
    straight:
      p1:
        pw_us: 2000.0
        rotation: CCW
      p2:
        pw_us: 1000.0
        rotation: CW
    left:
      p1:
        pw_us: 1000.0
        rotation: CW
      p2:
        pw_us: 1000.0
        rotation: CW
    right:
      p1:
        pw_us: 2000.0
        rotation: CCW
      p2:
        pw_us: 2000.0
        rotation: CCW
  water:
    name: pool
    beta_d_per_m: [0.9, 0.7, 1.0]
    beta_b_per_m: [0.8, 0.6, 0.9]
    b_inf_rgb: [0.16, 0.36, 0.4]
    forward_scatter_px_per_m: 0.0
    range_multiplier_min: 1.0
    range_multiplier_max: 1.0
    caustic_strength: 0.35
    particle_density_per_m3: 400.0
    temperature_c: 20.0
    density_kg_m3: 998.0
    current_mps: 0.0
    current_turbulence: 0.0
    head_heave_amplitude_m: 0.0
    head_heave_period_s: 2.5
  timeline:
    still_water_s: 30.0
    camera_start_after_run_s: 32.0
    frames_per_case: 40
    tail_s: 0.5
  cases:
    grid_x_m: [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6]
    grid_y_m: [0.7, 0.9, 1.7, 1.9, 2.9, 3.1]
    directions:
      - L
      - S
      - R
    turn_heading_deg: 45.0
    field_locations_m:
      - [0.6, 0.9]
      - [1.0, 0.9]
      - [1.4, 0.9]
      - [0.6, 1.9]
      - [1.0, 1.9]
      - [1.4, 1.9]
    offgrid_count: 126
    offgrid_heading_jitter_deg: 5.0
    limit: 0
    only:
      []
  camera:
    width_px: 320
    height_px: 240
    exposure: 1.0
    exposure_time_s: 0.02
    illumination: 1.0
    downwelling_k_factor: 1.0
    ambient_fraction: 0.35
    light_zenith_deg: 25.0
    light_azimuth_deg: 30.0
    sky_radiance: 1.6
    tile_size_m: 0.125
    grout_width_m: 0.004
    tile_rgb: [0.74, 0.84, 0.88]
    grout_rgb: [0.3, 0.33, 0.35]
    tile_variation: 0.06
    caustic_wavelength_m: 0.15
    caustic_slope_rms: 0.03
    caustic_waves: 6
    caustic_speed_factor: 1.0
    caustic_texel_m: 0.025
    caustic_max_gain: 4.0
    hull_rgb: [0.82, 0.82, 0.8]
    thruster_rgb: [0.05, 0.05, 0.055]
    propeller_rgb: [0.07, 0.07, 0.075]
    frame_rgb: [0.55, 0.56, 0.58]
    frame_specular: 0.35
    frame_shininess: 24.0
    propeller_blades: 3
    blade_fraction: 0.45
    jet_particles_full_thrust: 80
    jet_reference_thrust_n: 0.7
    jet_particle_diameter_m: 0.0015
    jet_length_m: 0.6
    jet_spread: 0.094
    bubble_fraction: 0.4
    snow_diameter_m: 8e-04
    snow_max_range_m: 1.5
    snow_albedo: 0.7
    vibration_amplitude_m: 0.0
    shift_limit_m: 0.02
    read_noise_sigma: 0.01
    shot_noise_sigma_full_scale: 0.012
    vignetting: 0.25
    gamma: 2.2
    forward_scatter_reference_width_px: 320.0
  acoustic:
    rays_background: 160
    rays_target: 240
    rays_frame: 64
    rays_image: 24
    beam_pattern: gaussian
    beam_width_3db_deg: 25.0
    echo_threshold_db: -50.0
    range_resolution_m: 0.03
    absorption_db_per_m: 0.02
    target_reflectivity: 0.8
    target_diffuse: 0.3
    target_lobe_deg: 20.0
    wall_reflectivity: 0.5
    floor_reflectivity: 0.5
    pool_diffuse: 0.002
    pool_lobe_deg: 5.0
    surface_reflectivity: 1.0
    surface_diffuse: 2e-04
    surface_lobe_deg: 3.0
    multipath: true
    assumed_sound_speed_mps: 1482.0
    noise_sigma_m: 0.003
    noise_sigma_per_m: 0.001
    outlier_probability: 0.02
    dropout_probability: 0.02
    ghost_probability: 0.005
    dropout_reading: nan
  wake:
    centreline_decay_b: 2.8
    spread_rate_s: 0.21
    turbulence_intensity: 0.25
    turbulence_time_s: 0.3
    front_speed_ratio: 0.5
    spin_up_s: 0.3
    intake_sink: true
    advect_with_current: true
  pressure:
    atmospheric_pa: 101325.0
    gravity_mps2: 9.81
    port_side_coefficient: -0.3
    port_back_coefficient: -0.4
    turbulence_port_correlation: 0.5
    offset_sd_pa: 400.0
    drift_sd_pa: 2.0
    drift_tau_s: 5.0
    white_noise_pa: 2.8
    quantization_pa: 1.0
    apply_head_heave: false
  vibration:
    amplitude_m: 0.003
    frequency_hz: 1.7
  trajectory:
    speed_mps: 0.01
    turn_rate_deg_s: 1.5
    wander_deg: 10.0
    wander_period_s: 40.0
  faults:
    []
  output:
    image_format: jpeg
    jpeg_quality: 90
rig:
  T_world_head:
    translation_m: [1.0, 0.5, 0.25]
    rpy_deg: [0.0, 0.0, 0.0]
  camera:
    intrinsics:
      width_px: 320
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
  - x040_y070_L
  - x040_y070_S
  - x040_y070_R
  - x040_y090_L
  - x040_y090_S
  - x040_y090_R
  - x040_y170_L
  - x040_y170_S
  - x040_y170_R
  - x040_y190_L
  - x040_y190_S
  - x040_y190_R
  - x040_y290_L
  - x040_y290_S
  - x040_y290_R
  - x040_y310_L
  - x040_y310_S
  - x040_y310_R
  - x060_y070_L
  - x060_y070_S
  - x060_y070_R
  - x060_y090_L
  - x060_y090_S
  - x060_y090_R
  - x060_y170_L
  - x060_y170_S
  - x060_y170_R
  - x060_y190_L
  - x060_y190_S
  - x060_y190_R
  - x060_y290_L
  - x060_y290_S
  - x060_y290_R
  - x060_y310_L
  - x060_y310_S
  - x060_y310_R
  - x080_y070_L
  - x080_y070_S
  - x080_y070_R
  - x080_y090_L
  - x080_y090_S
  - x080_y090_R
  - x080_y170_L
  - x080_y170_S
  - x080_y170_R
  - x080_y190_L
  - x080_y190_S
  - x080_y190_R
  - x080_y290_L
  - x080_y290_S
  - x080_y290_R
  - x080_y310_L
  - x080_y310_S
  - x080_y310_R
  - x100_y070_L
  - x100_y070_S
  - x100_y070_R
  - x100_y090_L
  - x100_y090_S
  - x100_y090_R
  - x100_y170_L
  - x100_y170_S
  - x100_y170_R
  - x100_y190_L
  - x100_y190_S
  - x100_y190_R
  - x100_y290_L
  - x100_y290_S
  - x100_y290_R
  - x100_y310_L
  - x100_y310_S
  - x100_y310_R
  - x120_y070_L
  - x120_y070_S
  - x120_y070_R
  - x120_y090_L
  - x120_y090_S
  - x120_y090_R
  - x120_y170_L
  - x120_y170_S
  - x120_y170_R
  - x120_y190_L
  - x120_y190_S
  - x120_y190_R
  - x120_y290_L
  - x120_y290_S
  - x120_y290_R
  - x120_y310_L
  - x120_y310_S
  - x120_y310_R
  - x140_y070_L
  - x140_y070_S
  - x140_y070_R
  - x140_y090_L
  - x140_y090_S
  - x140_y090_R
  - x140_y170_L
  - x140_y170_S
  - x140_y170_R
  - x140_y190_L
  - x140_y190_S
  - x140_y190_R
  - x140_y290_L
  - x140_y290_S
  - x140_y290_R
  - x140_y310_L
  - x140_y310_S
  - x140_y310_R
  - x160_y070_L
  - x160_y070_S
  - x160_y070_R
  - x160_y090_L
  - x160_y090_S
  - x160_y090_R
  - x160_y170_L
  - x160_y170_S
  - x160_y170_R
  - x160_y190_L
  - x160_y190_S
  - x160_y190_R
  - x160_y290_L
  - x160_y290_S
  - x160_y290_R
  - x160_y310_L
  - x160_y310_S
  - x160_y310_R
