# The cobot's hold on ACME as the cell measures it (latched, transient-local QoS), on <ns>/cobot_grip:
# published by the cell program / PLC from the cobot's tool I/O (acme-ur-cell, the simulated cobot of
# acme-cell). The sequencer's release (vacuum off) needs closed = true: with the gripper open, ACME
# hangs on the panel by its vacuum alone.
bool closed             # the gripper is closed on ACME's flange
string source           # what measured it, e.g. "UR tool digital output 16"
builtin_interfaces/Time stamp
