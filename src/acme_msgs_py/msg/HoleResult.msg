# What happened to one hole of a drilling job.
uint8 DRILLED=0
uint8 FAILED=1
uint8 SKIPPED=2                 # skipped by request (unreachable pose with skip_unreachable, or already drilled)
uint8 UNCONFIRMED=3             # started in an earlier run but not confirmed complete: needs the operator
string id
uint32 index                    # 0-based position in the goal's hole list
uint8 outcome
string reason                   # empty for DRILLED; else why (fault, limit, journal)
builtin_interfaces/Time start   # start of the hole (positioning)
builtin_interfaces/Time end
float64 peak_clamp_force        # N
float64 drill_time              # s, solenoid-on time
float64 normality_error         # rad, tool axis vs the surface normal at the drill: the bridge's (the sim knows its
                                # panel) at drill-on, else the planned one (a CAD normal); NaN unknown
