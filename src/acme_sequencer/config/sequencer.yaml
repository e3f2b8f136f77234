# Sequencer node (issue 4): the drilling sequence's process values, timeouts and planning speeds.
# SI units (m, N, s); *_wall_s are wall-clock seconds, every other time is ROS (sim) time.
# Read by `acme-sequencer --ros-args --params-file config/sequencer.yaml` and by `acme-drill --dry-run`.
/**/sequencer:
  ros__parameters:
    clamp_force_threshold_n: 700.0     # Table 3-2 threshold; a goal may ask for more
    clamp_force_margin: 1.1            # guarded press stops at 770 N so noise never dips below 700 N
    clamp_timeout_s: 5.0               # press start -> threshold, else the hole FAILS (job continues)
    press_overtravel_m: 0.003          # press at most 3 mm past the panel contact ("no panel" beyond)
    clearance_m: 0.003                 # retract height above the panel between holes (not full home)
    retract: clearance                 # default retract between holes: clearance | safe | home (a job may choose)
    safe_clearance_m: 0.025            # 'safe': above the panel, clear of stringers and fixtures
    drill_time_s: 5.0                  # thesis: at least 5 s to avoid jamming or bit deflection
    drill_end: time                    # time | feed_sensor (off at the feed-stroke end, >= drill_time_s)
    drill_timeout_s: 15.0              # feed_sensor mode: fail the hole when the sensor never fires
    attach_timeout_s: 3.0              # vacuum on -> every cup attached
    attach_attempts: 3                 # placements tried before the job stops
    max_consecutive_failures: 3        # clamp failures in a row that stop the job
    move_timeout_s: 30.0
    bridge_timeout_wall_s: 2.0         # joint_states silence = lost bridge (sim time stops with it)
    service_timeout_wall_s: 5.0
    feedback_period_wall_s: 0.1
    min_timeout_wall_s: 1.0            # a ROS-time timeout also needs this much wall time (fast sims)
    min_hole_spacing_m: 0.003          # holes closer than this are refused (a duplicate or a typo)
    max_holes: 5000                    # larger jobs need --allow-large (goal allow_large)
    max_estimated_s: 28800.0           # 8 h of estimated drilling, else --allow-large
    drill_time_margin_s: 5.0           # drill time (and drill_timeout_s) at least this below the bridge's drill_max_on_s
    optimise_order: true               # least CoreXY travel time; false = file order
    journal_dir: ''                    # '' = $ACME_JOURNAL_DIR, else ~/.local/state/acme/journal
    speeds:                            # planning/estimate until the bridge's machine_state gives the limits it enforces
      xy_motor_speed_m_s: 0.062        # thesis 3.7: 62 mm/s
      xy_motor_accel_m_s2: 0.5
      z_speed_m_s: 0.010               # thesis: 6-10 mm/s
      z_accel_m_s2: 1.0
      tilt_speed_rad_s: 0.5759586531581287   # 5.5 rev/min
      tilt_accel_rad_s2: 3.0
