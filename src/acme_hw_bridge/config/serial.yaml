# Serial backend of the bridge (issue 3): ports, baud rates, servo IDs, unit scales, tolerances.
# ROS params file of the `bridge` node; every `serial.*` name is a field of
# acme_hw_bridge.serial.backend.SerialConfig (serial.dynamixel.port -> dynamixel_port).
# Use it together with the bridge's own file:
#   acme-bridge --ros-args -r __ns:=/acme --params-file config/serial.yaml -p autostart:=true
# SI units. Per-servo arrays are in the order (corexy_a, corexy_b, tilt_b, tilt_a).
# Wiring and the I/O-board protocol: src/acme_hw_bridge/PROTOCOL.md.
/**/bridge:
  ros__parameters:
    backend: serial
    serial:
      cycle_period_s: 0.01            # one read-write cycle of both devices per 10 ms (100 Hz)
      z_stroke_m: 0.076               # d1 at full retraction (home); Z targets outside [0, stroke] are refused
      z_max_speed_m_s: 0.010          # Z actuators, thesis 6-10 mm/s
      z_max_acceleration_m_s2: 1.0    # Z start/stop a plan may assume (relay-driven: about at once)
      lock_dir: /run/lock             # UUCP lock files LCK..<tty> with the owner's PID
      open_timeout_s: 3.0             # configure fails when a device has not answered by then
      reconnect:
        initial_s: 0.05               # first delay before reopening a lost port, doubled per failure
        max_s: 2.0
      dynamixel:
        port: /dev/serial/by-id/usb-FTDI_FT232R_USB_UART-if00-port0   # U2D2 (TTL); by-id survives re-plugging
        baud_rate: 1000000
        servo_ids: [1, 2, 3, 4]       # corexy_a, corexy_b, tilt_b, tilt_a
        # Default machine: XM430-W210 servos (77 rev/min no-load at 12 V) on GT2 30-tooth pulleys: 77 mm/s
        # belt speed no-load for the 62 mm/s X-Y. Configure checks every max_velocity against each
        # servo's model and Velocity Limit register and refuses naming both.
        pulley_radius_m: 0.0095493    # GT2 30-tooth pulley (pitch radius): belt travel per shaft rad
        tilt_gear_ratio: 1.0          # tilt rad per shaft rad (direct drive)
        directions: [1, 1, 1, 1]      # per servo: 1, or -1 for one mounted the other way round (joint sign)
        max_temperature_degc: 70.0    # servo_temperature fault above this (the servos shut down at 80 degC)
        input_voltage_range_v: [10.5, 14.8]   # servo_voltage fault outside (12 V supply; slow and weak below)
        offsets: [0.0, 0.0, 0.0, 0.0] # joint value at shaft angle 0 (m, m, rad, rad), from homing
        max_velocity: [0.062, 0.062, 0.576, 0.576]   # m/s, m/s, rad/s, rad/s: 62 mm/s X-Y, 5.5 rev/min tilts
        max_acceleration: [0.5, 0.5, 3.0, 3.0]       # m/s^2, m/s^2, rad/s^2, rad/s^2 (servo profile)
        homing_stops: [0.0, 0.0, -0.20944, -0.20944]   # X m, Y m, tilt B rad, tilt A rad at the low hard stops
        homing_speed: [0.010, 0.1]    # m/s X-Y, rad/s tilts while homing against the stops
        homing_current_fraction: 0.3  # of the servos' current limit while homing (a stall, not a crash)
        latency_s: 0.008              # adapter latency timer + return delay; status timeout = bytes + 2 x this
        watchdog_timeout_s: 0.5       # servos' bus watchdog (20 ms steps, <= 2.54 s): they stop when the bridge is silent
        comm_error_tolerance: 3       # consecutive failed sync reads tolerated; the next one is comm_loss
        hardware_error_tolerance: 0   # consecutive cycles with a hardware error tolerated before servo_fault
      io_board:
        port: /dev/serial/by-id/usb-ACME_IO_board-if00   # microcontroller beside the Pi (USB CDC)
        baud_rate: 921600
        hx711_rate_hz: 80             # HX711 RATE pin: 10 or 80 samples/s
        watchdog_timeout_s: 0.25      # board: drill off and Z retracted when no SetOutputs for this long
        reply_timeout_s: 0.02         # wait for each Status
        min_air_pressure_pa: 620000.0 # 90 psi: below it the board keeps the drill valve closed
        comm_error_tolerance: 3       # consecutive missing/corrupt replies tolerated; the next one is comm_loss
