# Active vibration control of the drilling nose (issue 6): ROS params file of the `avc` node,
# also read by `acme-avc-compare`. SI units. Limits may not exceed the H2W NCM01-19-050-2I rating
# (66.8 N peak, 22.3 N continuous, +-3.2 mm); gains that destabilise the loop on the structural
# model are refused at start-up with the unstable pole.
/**/avc:
  ros__parameters:
    mode: sim                     # sim: lockstep with the structural model; live: real-time loop
    step: auto                    # controller + supervisor per sample: compiled (C, built by `make env`) |
                                  # python (the reference) | auto: compiled when built, else python
    rate_hz: 5000.0               # control loop rate
    telemetry_rate_hz: 50.0       # avc/telemetry and /diagnostics
    controller: velocity_fb_tone_ff   # thesis_pp | velocity_fb | velocity_fb_tone_ff
    spindle_frequency_hz: 70.18   # drill speed when told (4.4.2 measured; 83.3 nominal)
    spindle_source: estimated     # estimated: tracked from the accelerometer | told: spindle_frequency_hz
    spindle:
      band_hz: [45.0, 110.0]      # range the spindle fundamental may take
    engage_on_drill: true         # engage while tool_state.drill_on (avc/enable works too)
    gravity_base_m_s2: [0.0, 0.0, -9.80665]  # gravity in {0} (a horizontal panel); with the tilts in
                                  # joint_states it gives the moving mass's weight along the damper axis
    live:                         # mode: live: the loop in a process of its own (docs/avc-live.md)
      cpu: -1                     # core it is pinned to: -1 = the first isolated core, else the last
      priority: 80                # SCHED_FIFO priority 1..99 (0: SCHED_OTHER); warns where refused
      spin_fraction: 0.6          # of each period spent spinning to the deadline (sleeps before); at most
                                  # 0.8: a SCHED_FIFO task busy > 95 % of a second is throttled for 50 ms
      stall_periods: 50           # no period for this long: amplifier off, loop killed, fault latched
                                  # (this VM stops the loop for up to ~20 ms; PREEMPT_RT + isolated core: 5)
      start_timeout_s: 60.0       # the loop process must run this long after the node starts
      sim_plant: nominal          # plant-set variant the simulated damper (this repo's stand-in for the
                                  # amplifier and accelerometer driver) runs on; the controllers keep the model
      wake_latency_us: -1         # >= 0: while the loop runs no core idles deeper than this (PM QoS,
                                  # /dev/cpu_dma_latency, root): 0 on a dedicated real-time host; on
                                  # this VM polling vCPUs get the VM stopped for 25 ms, hence -1 (off)
    sim_load_case: drilling       # sim mode load while engaged: drilling | sine | step | none
    sim_real_time_factor: 0.0     # sim pacing: 0 = as fast as possible, 1 = real time
    limits:
      peak_force_n: 66.8
      continuous_force_n: 22.3    # RMS over thermal_window_s
      thermal_window_s: 1.0
      stroke_m: 0.0032
    sensors:
      accel_noise_m_s2_rms: 0.1
      position_noise_m_rms: 1.0e-6
      latency_samples: 1
    # Gains: thesis_pp from the search of `acme-avc-compare` (5 kHz, home pose); velocity_fb from its
    # robust search over the plant set (`acme-avc-compare --robust-tune`: best worst-case step case
    # with the stroke held to 90 % on every plant).
    thesis_pp:
      kp_vib_kg: 2.4
      kp_pos_n_m: 300.0
    velocity_fb:
      damping_n_s_m: 450.0
      centring_n_m: 156.25
      centring_damping_n_s_m: 15.625
      highpass_hz: 4.8
      stroke_rate_hz: 300.0
      accel_highpass_hz: 2.0      # high-pass before the integrator: offsets, drift, gravity leave no force
      centring_integral_n_m_s: 3000.0   # integral stroke centring (gravity on the moving mass when tilted)
      integral_limit_n: 5.0       # anti-windup: largest force of the integral term
      warmup_s: 0.3               # output ramped in while the high-pass settles on engaging
    tone_ff:
      harmonics: [1, 2, 3]
      convergence_s: [0.08, 0.25, 0.5]
      force_budget_rms_n: 21.5    # RMS force feedback + feedforward may use together (thermal 22.3)
      budget_window_s: 0.2        # averaging of the feedback's share of that budget
      delay_factor: 15.0          # convergence time >= 15 x the secondary path's group delay
      leakage_s: 5.0              # weights nothing sustains fade with this time constant
      design_set: robust          # gain schedule designed over the plant set (robust) or the model only (nominal)
    supervisor:
      ramp_s: 0.05
      growth_window_s: 0.05
      growth_ratio: 1.5
      growth_windows: 4
      growth_floor_m_s2: 1.0
      accel_rms_limit_m_s2: 60.0
      stop_hits_per_s: 20
      stale_samples: 10
      overruns_per_s: 500         # missed deadlines a second (10 % at 5 kHz): one costs one period of
                                  # delay, the feedback holds up to 9 (stalls are the watchdog's)
