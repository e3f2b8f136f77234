"""The bridge's ``/diagnostics``: one status per subsystem, per backend device and for the node, in its namespace."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from acme_common.diagnostics import status_name
from acme_common.joints import JOINT_NAMES

from .backend import MachineState, Subsystem
from .control import ControlLoop
from .stamps import to_header

__all__ = ['diagnostic_array', 'rate_and_jitter']


def rate_and_jitter(stamps) -> tuple[float, float]:
    """Mean rate (Hz) and interval standard deviation (s) of a series of stamps; zeros below 3."""
    if len(stamps) < 3:
        return 0.0, 0.0
    intervals = np.diff(np.asarray(stamps))
    return float(1.0 / np.mean(intervals)), float(np.std(intervals))


def diagnostic_array(control: ControlLoop, backend_name: str, state: MachineState, now: float,
                     publish_stamps: Mapping[str, object], namespace: str) -> DiagnosticArray:
    """Statuses ``<ns>/bridge: <subsystem>``, ``<ns>/bridge: backend <device>``, ``<ns>/bridge: node`` (lock held).

    Levels: ERROR with a fault, STALE when stale, else OK.
    """
    interlocks = control.interlocks
    statuses = []
    for subsystem, health in interlocks.health(state, now).items():
        if health.faults:
            level, message = DiagnosticStatus.ERROR, '; '.join(f.message for f in health.faults)
        elif health.stale:
            level, message = DiagnosticStatus.STALE, f'stale: no fresh sample for {health.age_s:.3f} s'
        else:
            level, message = DiagnosticStatus.OK, 'ok'
        values = [KeyValue(key='age_s', value=f'{health.age_s:.4f}'),
                  KeyValue(key='sample_rate_hz', value=f'{health.sample_rate_hz:.2f}'),
                  KeyValue(key='stale', value=str(health.stale).lower()),
                  KeyValue(key='faults', value=', '.join(str(f) for f in health.faults))]
        if subsystem is Subsystem.SERVOS:
            lost = [name for name, known in zip(JOINT_NAMES, state.joints.referenced) if not known]
            referencing = control.backend.referencing
            values += [KeyValue(key='referenced', value='false' if lost else 'true'),
                       KeyValue(key='referencing', value=str(referencing).lower())]
            if lost and level == DiagnosticStatus.OK:
                level = DiagnosticStatus.WARN
                message = (f'referencing against the hard stops: {", ".join(lost)}' if referencing
                           else f'not referenced (home them): {", ".join(lost)}')
        statuses.append(DiagnosticStatus(level=level, name=status_name(namespace, 'bridge', subsystem.value),
                                         message=message, hardware_id='acme', values=values))
    faults = interlocks.active_faults
    values = [KeyValue(key='lifecycle', value='active' if control.active else 'inactive'),
              KeyValue(key='backend', value=backend_name),
              KeyValue(key='faults', value=', '.join(str(f) for f in faults)),
              KeyValue(key='last_fault_reaction', value=control.last_reaction)]
    for topic, stamps in publish_stamps.items():
        rate, jitter = rate_and_jitter(stamps)
        values += [KeyValue(key=f'{topic}_rate_hz', value=f'{rate:.2f}'),
                   KeyValue(key=f'{topic}_jitter_s', value=f'{jitter:.5f}')]
    for device, details in control.backend.diagnostics().items():
        # One status per device, with its own hardware_id: ERROR while disconnected or stale.
        if details.get('connected') == 'false':
            level, message = DiagnosticStatus.ERROR, f'{backend_name}: disconnected ({details.get("last_error", "")})'
        elif details.get('stale') == 'true':
            level, message = DiagnosticStatus.ERROR, f'{backend_name}: stale (no fresh reply)'
        else:
            level, message = DiagnosticStatus.OK, backend_name
        statuses.append(DiagnosticStatus(
            level=level, name=status_name(namespace, 'bridge', f'backend {device}'), message=message,
            hardware_id=f'acme/{device}' + (f' {details["port"]}' if 'port' in details else ''),
            values=[KeyValue(key=k, value=str(v)) for k, v in details.items()]))
    statuses.append(DiagnosticStatus(
        level=DiagnosticStatus.ERROR if faults else DiagnosticStatus.OK, name=status_name(namespace, 'bridge', 'node'),
        message=('faults: ' + ', '.join(str(f) for f in faults) + f' ({control.last_reaction})')
        if faults else 'ok', hardware_id='acme', values=values))
    return DiagnosticArray(header=to_header(now), status=statuses)
