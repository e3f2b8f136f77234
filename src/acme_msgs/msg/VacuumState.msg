# Vacuum of the suction cups and the state of the vacuum (Venturi) solenoid valve.
std_msgs/Header header
string[] cup_names              # e.g. cup_1..cup_4, same order as the arrays below
float64[] vacuum                # Pa, gauge vacuum below ambient (positive = suction)
bool[] attached                 # per cup: vacuum above the attach threshold
float64 attach_threshold        # Pa, gauge vacuum above which a cup counts as attached
bool valve_open                 # vacuum generator solenoid commanded on
bool all_attached               # every cup attached
bool stale                      # true when the vacuum sensors are not being read
