# Drill, valves and Z actuators: the discrete state of the end-effector.
std_msgs/Header header
# drill_inhibit: why the board keeps the drill valve closed (or closed it), as the board reports it;
# the values are the I/O board's own (firmware/io_board/io_board_core.py INHIBIT_*).
uint8 INHIBIT_NONE=0
uint8 INHIBIT_NOT_REQUESTED=1   # the host did not ask for it
uint8 INHIBIT_FAULT=2           # a latched board fault (watchdog, load cell, ...)
uint8 INHIBIT_CLAMP=3           # clamp force below the minimum (or the hold minimum while open)
uint8 INHIBIT_VACUUM=4          # a cup's vacuum below the minimum
uint8 INHIBIT_AIR=5             # supply air below the minimum
uint8 INHIBIT_Z_MOVING=6        # Z not standing still
uint8 INHIBIT_STOP_INPUT=7      # emergency-stop or cobot-stop input
uint8 INHIBIT_ON_TIME=8         # the on-time limit was reached
bool drill_on                   # drill solenoid commanded on
bool drill_valve_open           # drill valve as the board reports it (measured)
uint8 drill_inhibit
float64 air_pressure            # Pa, supply air gauge pressure as measured
float64 drill_feed              # m, drill feed-stroke position (0 = retracted, up to 0.032)
bool feed_at_end                # feed-stroke end sensor reached
bool nose_pressed               # nose in contact with the panel (clamp force above contact level)
bool z_synchronised             # the four Z actuators agree within tolerance
float64 z_sync_error            # m, largest spread between the four Z actuators
float64 normality_error         # rad, angle between the tool axis and the panel normal under the nose (NaN: unknown; the sim knows its panel)
string fault                    # empty when healthy, else the active fault (e.g. "vacuum_lost: cup_2")
