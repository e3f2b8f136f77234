"""The machine's mode as ``machine_state`` reports it (pure: no rclpy).

:func:`machine_summary` condenses the control loop's view (latched faults, references, the running
motion or drill, the referencing run) into one :class:`MachineSummary`; the publisher sends it
when it changes and periodically. The mode is the first that applies, in this order: e-stop,
fault, referencing, unreferenced, drilling, pressing, moving, ready (see ``MachineState.msg``).
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

from .backend import FaultCode, MachineState
from .control import ControlLoop

__all__ = ['MachineMode', 'MachineSummary', 'machine_summary']

_STOP_CODES = (FaultCode.EMERGENCY_STOP, FaultCode.COBOT_STOP)


class MachineMode(enum.Enum):
    """The modes of ``acme_msgs/MachineState`` (value: the message's constant)."""

    UNREFERENCED = 0
    REFERENCING = 1
    READY = 2
    MOVING = 3
    PRESSING = 4
    DRILLING = 5
    FAULT = 6
    ESTOP = 7

    @property
    def label(self) -> str:
        """The mode in words (``mode_name``): ``e-stop``, ``ready``, ..."""
        return 'e-stop' if self is MachineMode.ESTOP else self.name.lower()


@dataclass(frozen=True)
class MachineSummary:
    """What ``machine_state`` carries, without its stamp (equal summaries need not be sent again).

    Attributes
    ----------
    mode : MachineMode
    active : bool
        Commands accepted (lifecycle *active*).
    joint_referenced : tuple of 5 bool
        Per joint, in the order of ``JOINT_NAMES``.
    max_velocity, max_acceleration : tuple of 5 float
        The effective limits, m/s and rad/s, m/s^2 and rad/s^2.
    faults : tuple of (str, str)
        Every latched fault: ("code: target", message), oldest first.
    """

    mode: MachineMode
    active: bool
    joint_referenced: tuple[bool, ...]
    max_velocity: tuple[float, ...]
    max_acceleration: tuple[float, ...]
    faults: tuple[tuple[str, str], ...]

    @property
    def referenced(self) -> bool:
        return all(self.joint_referenced)


def machine_summary(control: ControlLoop, state: MachineState) -> MachineSummary:
    """The summary of the machine now (lock held), from the control loop and the latest state."""
    interlocks = control.interlocks
    faults = interlocks.active_faults
    referenced = tuple(state.joints.referenced)
    if any(f.code in _STOP_CODES for f in faults):
        mode = MachineMode.ESTOP
    elif faults:
        mode = MachineMode.FAULT
    elif control.backend.referencing:
        mode = MachineMode.REFERENCING
    elif not all(referenced):
        mode = MachineMode.UNREFERENCED
    elif state.tool.drill_on or control.drilling:
        mode = MachineMode.DRILLING
    elif control.pressing or interlocks.nose_pressed(state):
        mode = MachineMode.PRESSING
    elif control.motions_running:
        mode = MachineMode.MOVING
    else:
        mode = MachineMode.READY
    limits = control.motion_limits
    return MachineSummary(mode, control.active, referenced, limits.max_velocity, limits.max_acceleration,
                          tuple((str(f), f.message) for f in faults))
