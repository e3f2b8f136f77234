# Operator panel (issue 14): `acme-hmi` reads this file (not a ROS node's parameters: the panel is a web server
# with a client node of the graph). Paths are relative to the directory acme-hmi starts in.
hmi:
  host: 127.0.0.1            # localhost only; --host 0.0.0.0 for the cell network (an access token is then required)
  port: 8080
  programs_dir: samples      # drilling programs the Job screen lists (*.txt, *.csv)
  upload_dir: runs/uploads   # where uploads are stored (sanitised names, text only)
  upload_max_bytes: 1048576
  report_dir: runs           # run reports (as acme-drill writes them); the History screen lists them
  command_log: runs/hmi-commands.jsonl   # every command with who and when
  engineer_pin: "2468"       # jog and job settings; change it on the machine (or ACME_HMI_ENGINEER_PIN)
  push_rate_hz: 15.0         # machine state pushed to each page
  stale_after_s: 1.0         # a topic silent this long shows stale
  jog_deadman_s: 0.5         # a held jog key unheard of this long stops the axis
  jog_speed_scale: 0.25      # default jog speed, fraction of each axis' maximum
