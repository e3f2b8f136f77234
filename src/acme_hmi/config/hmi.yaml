# Operator panel (issue 14): `acme-hmi` reads this file (not a ROS node's parameters: the panel is a web server
# with a client node of the graph). Paths are relative to the directory acme-hmi starts in.
hmi:
  host: 127.0.0.1            # localhost only; --host 0.0.0.0 for the cell network (the access token is always required)
  port: 8080
  programs_dir: samples      # drilling programs the Job screen lists (*.txt, *.csv)
  upload_dir: runs/uploads   # where uploads are stored (sanitised names, text only)
  upload_max_bytes: 1048576
  report_dir: runs           # run reports (as acme-drill writes them); the History screen lists them
  command_log: runs/hmi-commands.jsonl   # every command with who and when
  pin_file: ~/.config/acme/hmi-pin.json   # the engineer PIN's salted scrypt hash (acme-hmi --set-pin); no PIN ships
  pin_max_tries: 5           # wrong PINs in a row that lock every engineer login ...
  pin_lockout_s: 300.0       # ... for this long
  pin_throttle_s: 1.0        # wait after a wrong PIN, doubling with each further one
  engineer_idle_s: 300.0     # the engineer role ends after this long without a command from its tab
  takeover_timeout_s: 15.0   # a request for control the holder does not answer is granted after this long
  url_file: ~/.local/state/acme/hmi-{port}.url   # the URL with this start's token (0600) for the kiosk; "" = none
  server_names: ""           # more names the panel is reached by, comma-separated (e.g. acme-pi.cell.lan)
  tls_certificate: ""        # HTTPS on the cell network: a PEM certificate ...
  tls_key: ""                # ... and its key (both, or neither)
  push_rate_hz: 15.0         # machine state pushed to each page
  stale_after_s: 1.0         # a topic silent this long shows stale
  jog_deadman_s: 0.5         # a held jog key unheard of this long stops the axis
  jog_speed_scale: 0.25      # default jog speed, fraction of each axis' maximum
