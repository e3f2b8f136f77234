# The bridge's machine state: what ACME is doing, whether it may move, and every active fault.
# Latched (transient_local, depth 1): a late subscriber gets the current state at once. Published on
# every change and every machine_state_period_s (1 s). SI units.
std_msgs/Header header

# mode: the most important that applies, in this order of precedence:
uint8 MODE_ESTOP = 7            # emergency stop or cobot safety stop latched: drill off, Z stopped
uint8 MODE_FAULT = 6            # a fault latched (see faults): drill off, Z retracted; home clears it once gone
uint8 MODE_REFERENCING = 1      # referencing run of the servo axes against their hard stops
uint8 MODE_UNREFERENCED = 0     # a servo axis does not know its position (power-on, reboot): no motion until referenced
uint8 MODE_DRILLING = 5         # the drill is on
uint8 MODE_PRESSING = 4         # a guarded Z press runs, or the nose is pressed onto the panel
uint8 MODE_MOVING = 3           # a motion (move_to, home) runs
uint8 MODE_READY = 2            # referenced, idle, no fault
uint8 mode
string mode_name                # the mode in words: unreferenced, referencing, ready, moving, pressing, drilling, fault, e-stop

bool active                     # lifecycle state active: commands accepted
bool referenced                 # every joint knows its position
string[] joint_names            # acme_common.joints.JOINT_NAMES, the order of the arrays below
bool[] joint_referenced         # per joint
float64[] max_velocity          # m/s (d1, corexy belts), rad/s (tilts): the speed limits the bridge enforces
float64[] max_acceleration      # m/s^2, rad/s^2: the drives' acceleration limits (what a plan may assume)

string[] faults                 # every active fault as "code: target" (e.g. "vacuum_lost: cup_2"), oldest first
string[] fault_messages         # the same faults in words, same order
