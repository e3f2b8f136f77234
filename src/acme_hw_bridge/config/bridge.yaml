# Hardware bridge (issue 3): ROS params file of the lifecycle node `bridge`. SI units (m, rad, N, Pa, s).
#   acme-bridge --ros-args -r __ns:=/acme -r /clock:=/acme/clock --params-file config/bridge.yaml \
#               --params-file config/kinematics.yaml      # kinematic_model, the one switch (default thesis_table_4_1)
# For the real machine add config/serial.yaml (it sets `backend: serial` and the `serial.*` names).
# Every name is validated at configure; a bad one fails the transition naming it.
/**/bridge:
  ros__parameters:
    backend: sim                  # sim | serial
    autostart: false              # true: configure + activate at start (no lifecycle manager needed)
    joint_state_rate_hz: 100.0    # joint_states and tcp_pose, in backend time (sim time under sim)
    status_rate_hz: 20.0          # vacuum, tool_state, move_to feedback
    diagnostics_period_s: 1.0     # /diagnostics
    machine_state_period_s: 1.0   # machine_state (latched) at least this often, and on every change
    max_loop_rate_hz: 250.0       # wall-clock cap of the control loop (bounds the CPU at sim speed-up)
    clock_rate_hz: 100.0          # /clock messages per wall second (sim backend)
    goal_tolerance_m: 2.0e-4      # move_to: a joint is there within this (d1, LA, LB)
    goal_tolerance_rad: 2.0e-3    # ... and this (tilts)
    move_timeout_margin_s: 5.0    # a phase times out after 2 x its duration + this
    limits:                       # acme_kinematics.JointLimits (recommended workspace, +-10 deg tilts)
      d1_min_m: 0.0
      d1_max_m: 0.076
      x_min_m: 0.0
      x_max_m: 0.267
      y_min_m: 0.0
      y_max_m: 0.212
      tilt_max_rad: 0.17453292519943295
    interlocks:
      max_velocity: [0.010, 0.062, 0.062, 0.5759586531581287, 0.5759586531581287]  # d1, LA, LB, tilts
      clamp_force_threshold_n: 600.0    # drill only at or above (passive normalisation needs 565.77 N)
      clamp_hysteresis_n: 100.0         # clamp_lost below threshold - this while drilling
      max_clamp_force_n: 1500.0         # every Z descent stops here at the latest (thesis: 1500-2360 N max)
      contact_force_n: 30.0             # nose counts as pressed above this
      attach_threshold_pa: 50000.0      # cup attached above this gauge vacuum
      vacuum_hysteresis_pa: 2000.0      # ... and stays attached until this far below it (gauge noise)
      state_timeout_s: 0.25             # servo / Z / vacuum / tool samples older than this are stale
      load_cell_timeout_s: 0.0          # 0 = 3.5 HX711 sample periods, at least 0.15 s
      stuck_samples: 10                 # identical load-cell samples in a row = stuck
      noise_limit_n: 40.0               # load-cell noise (robust RMS) above this = noisy
      z_sync_tolerance_m: 0.001         # spread of the four Z actuators
      retracted_clearance_m: 0.002      # Z within this of d1 max counts as retracted
      drill_max_on_s: 30.0              # drill on longer = drill_timeout (dead-man); sequencer drills 5 s
      xy_clearance_m: 0.002             # X-Y and tilt moves only with Z this far above the last contact
      drill_requester_timeout_s: 0.6    # drill action: off when its client sends no heartbeat this long (wall)
      press_overshoot_fraction: 0.04    # bounded press: a guarded descent slows so the peak stays within this
      contact_stiffness_n_per_m: 2.77e6 # ... assuming this panel stiffness (Appendix C)
      drill_valve_open_timeout_s: 0.3   # drill goal fails when the board has not opened the valve by then
      min_air_pressure_pa: 620000.0     # drill refused below this supply air (never below the board's 620 kPa)
    sim:                          # acme_hw_bridge.sim.SimConfig (defaults: the thesis' figures)
      real_time_factor: 1.0       # sim seconds per wall second
      step_s: 0.0025              # physics step
      seed: 0
      initial_q: [0.076, 0.0275, 0.2395, 0.0, 0.0]   # home
      z_speed_m_s: 0.010          # 6-10 mm/s: the top, as the bounded press makes a fast approach safe
      panel_contact_d1_m: 0.030   # d1 at which the nose meets the panel at its apex (TCP z = d1 - 0.05775 m)
      panel_shape: plane          # plane | cylinder | sphere | saddle | grid (sim/panel.py)
      panel_apex_xy_m: [0.2944, 0.28547]   # panel origin (a curved shape's apex) in {0}: the TCP at home
      panel_yaw_rad: 0.0          # panel turned about z0; 0: a cylinder's axis along x0 (normals lean along y0)
      panel_radius_m: 1.0         # cylinder / sphere radius, saddle's convex radius
      panel_second_radius_m: 1.0  # saddle's concave radius
      panel_grid_file: ''         # grid: CSV x_m,y_m,z_m,nx,ny,nz in the panel frame
      nose_radius_m: 0.015        # flat nose face (thesis 3.3: 30 mm); pressed at a tilt its rim bears first
      contact_stiffness_n_per_m: 2.77e6   # Appendix C suction-cup normal test (Table 4-3: 3.37e6 per cup)
      actuator_force_limit_n: 2000.0      # stall force of the four Z actuators together
      load_cell_rate_hz: 80.0     # HX711: 10 or 80
      load_cell_noise_n: 2.0
      vacuum_max_pa: 80000.0
      vacuum_pump_time_constant_s: 0.4
      cup_leak_rates_pa_s: [500.0, 500.0, 500.0, 500.0]
      drill_feed_rate_m_s: 0.0064 # 32 mm stroke in 5 s (<= 0.020)
      drill_thrust_n: 150.0
      spindle_frequency_hz: 70.18
      spindle_force_amplitude_n: 20.0
      supply_air_pa: 700000.0     # shop air at the machine; the board keeps the drill closed below 620 kPa
      # Faults from configuration: "<kind> [target=..] [magnitude=..] [at_s=..]", e.g.
      # faults: ["seal_loss target=cup_3 at_s=20.0", "load_cell_noisy magnitude=150 at_s=40"]
