# What happened to one hole of a drilling job.
uint8 DRILLED=0
uint8 FAILED=1
uint8 SKIPPED=2                 # skipped by request (unreachable pose with skip_unreachable, or already drilled)
uint8 UNCONFIRMED=3             # started in an earlier run but not confirmed complete: acme-drill resolve
string id
uint32 index                    # 0-based position in the goal's hole list
uint8 outcome
# error_code: why the hole is not DRILLED (NONE when it is); the sequencer decides on it, reason is for people.
uint8 NONE=0
uint8 UNREACHABLE=1             # the pose is outside the kinematic model's reach
uint8 ALREADY_DRILLED=2         # the job's journal says so (resume)
uint8 MOVE_FAILED=3             # positioning failed (see move_error_code)
uint8 CLAMP_FAILED=4            # the guarded press did not reach the clamp force
uint8 DRILL_FAILED=5            # the drill did not run its on-time (see drill_error_code, drill_inhibit)
uint8 FAULT=6                   # a machine fault
uint8 CANCELED=7
uint8 NOT_STARTED=8             # the job ended before this hole
uint8 INTERRUPTED=9             # UNCONFIRMED: started in an earlier run, not confirmed complete
uint8 error_code
uint8 move_error_code           # MoveTo error code when MOVE_FAILED or CLAMP_FAILED
uint8 drill_error_code          # Drill error code when DRILL_FAILED
uint8 drill_inhibit             # ToolState.INHIBIT_* the board gave when DRILL_FAILED
string reason                   # empty for DRILLED; else why (fault, limit, journal)
builtin_interfaces/Time start   # start of the hole (positioning)
builtin_interfaces/Time end
float64 peak_clamp_force        # N
float64 drill_time              # s the board reported the drill valve open (measured on-time)
# For the run report (traceability):
float64[] measured_pose         # x, y, z (m), a, b (rad) from the measured joints when the drill came on; empty if not
float64 mean_clamp_force        # N, mean while drilling (0 if it did not drill)
bool feed_end_reached           # the feed-stroke end sensor fired while drilling
float64 vibration_rms           # m/s^2, AVC nose acceleration RMS while drilling; NaN when the AVC did not run
string avc_state                # '' when the AVC did not run; else "engaged", "off" and the supervisor's reason
float64 start_utc               # wall clock, s since the epoch (UTC)
float64 end_utc
float64 normality_error         # rad, tool axis vs the surface normal at the drill: the bridge's (the sim knows its
                                # panel) at drill-on, else the planned one (a CAD normal); NaN: not drilled or no normal
