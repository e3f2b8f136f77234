# Handshake for the cobot program or cell PLC (latched, transient-local QoS).
uint8 IDLE=0
uint8 READY_FOR_PLACEMENT=1     # ACME homed and waiting for the cobot to place it and confirm
uint8 ATTACHED=2                # vacuum attached: the cobot may release its grip / go compliant
uint8 DRILLING=3
uint8 DONE=4                    # job finished, Z retracted, drill off; vacuum still on
uint8 RELEASED=5                # vacuum off: the cobot may lift ACME
uint8 FAULT=6                   # drill off, Z retracted; see detail
uint8 state
string job_id
string detail
builtin_interfaces/Time stamp
