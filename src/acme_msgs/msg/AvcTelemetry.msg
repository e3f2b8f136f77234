# Active vibration control telemetry (published at 50-100 Hz).
std_msgs/Header header
bool engaged                    # controller output enabled (ramped in)
string controller               # controller name
float64 accel_rms               # m/s^2, RMS nose acceleration along X over the telemetry window
float64 accel_rms_uncontrolled  # m/s^2, same without control where known (sim), NaN otherwise
float64 force                   # N, latest actuator force command after limits
float64 force_rms               # N, thermal RMS force over the thermal window
float64 stroke                  # m, moving-mass position relative to centre
bool force_saturated            # peak or thermal force limit active in the window
bool stroke_at_stop             # moving mass hit an end stop in the window
float64 loop_rate               # Hz, achieved control-loop rate
float64 loop_jitter_p99         # s, 99th percentile of |period - nominal|
uint32 overruns                 # loop periods that missed their deadline since start
string supervisor               # empty when healthy, else why the supervisor ramped the actuator off
float64 spindle_frequency       # Hz, spindle frequency the feedforward runs at (tracked or told), NaN while unlocked
bool spindle_locked             # the tracker holds a spindle tone (always true when the frequency is told)
float64 gravity_axis            # m/s^2, gravity along the damper axis fed forward (from the tilts in joint_states)
