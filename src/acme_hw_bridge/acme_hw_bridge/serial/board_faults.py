"""The I/O board's fault bits as the backend contract's faults: one table for every backend that
reads the board's Status (the serial backend, and the sim, whose board is the same firmware core)."""
from acme_hw_bridge import backend as api
from acme_hw_bridge.serial.io_board import BoardFault

__all__ = ['BOARD_FAULTS', 'track_board_faults']

BOARD_FAULTS = {
    BoardFault.WATCHDOG: (api.FaultCode.COMM_LOSS, api.Subsystem.Z_ACTUATORS,
                          'I/O board watchdog tripped (no SetOutputs, or the control loop stood still): '
                          'drill off, Z retracted'),
    BoardFault.Z_SYNC: (api.FaultCode.Z_OUT_OF_SYNC, api.Subsystem.Z_ACTUATORS, 'I/O board: Z actuators out of sync'),
    BoardFault.LOAD_CELL: (api.FaultCode.LOAD_CELL_STALE, api.Subsystem.LOAD_CELL, 'I/O board: HX711 not converting'),
    BoardFault.Z_OVERLOAD: (api.FaultCode.BACKEND_ERROR, api.Subsystem.Z_ACTUATORS,
                            'I/O board: Z actuator current limit'),
    BoardFault.ESTOP: (api.FaultCode.EMERGENCY_STOP, api.Subsystem.TOOL,
                       'I/O board: emergency stop: drill off, Z stopped (release it, then home)'),
    BoardFault.COBOT_STOP: (api.FaultCode.COBOT_STOP, api.Subsystem.TOOL,
                            'I/O board: cobot safety stop: drill off, Z stopped (released, then home)'),
    BoardFault.AIR_PRESSURE: (api.FaultCode.AIR_PRESSURE, api.Subsystem.TOOL,
                              'I/O board: air pressure fell below its minimum while drilling'),
    BoardFault.DRILL_TIMEOUT: (api.FaultCode.DRILL_TIMEOUT, api.Subsystem.TOOL,
                               'I/O board: drill on-time limit reached, drill turned off'),
    BoardFault.CLAMP_LOST: (api.FaultCode.CLAMP_LOST, api.Subsystem.LOAD_CELL,
                            'I/O board: clamp force fell below the hold minimum while drilling'),
    BoardFault.VACUUM_LOST: (api.FaultCode.VACUUM_LOST, api.Subsystem.VACUUM,
                             "I/O board: a cup's vacuum fell below its minimum while drilling"),
}


def track_board_faults(faults, bits, stamp_s):
    """Update ``faults`` (key ``('board', BoardFault)`` -> Fault) to the bits of a Status.

    A fault already present keeps its ``since_s``; one the board no longer reports goes.
    """
    for fault, (code, subsystem, message) in BOARD_FAULTS.items():
        key = ('board', fault)
        if fault in bits:
            if key not in faults:
                faults[key] = api.Fault(code, subsystem, 'io_board', message, stamp_s)
        else:
            faults.pop(key, None)
