# Drill, valves and Z actuators: the discrete state of the end-effector.
std_msgs/Header header
bool drill_on                   # drill solenoid commanded on
float64 drill_feed              # m, drill feed-stroke position (0 = retracted, up to 0.032)
bool feed_at_end                # feed-stroke end sensor reached
bool nose_pressed               # nose in contact with the panel (clamp force above contact level)
bool z_synchronised             # the four Z actuators agree within tolerance
float64 z_sync_error            # m, largest spread between the four Z actuators
float64 normality_error         # rad, angle between the tool axis and the panel normal under the nose (NaN: unknown; the sim knows its panel)
string fault                    # empty when healthy, else the active fault (e.g. "vacuum_lost: cup_2")
