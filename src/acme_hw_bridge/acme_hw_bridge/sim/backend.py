"""`SimBackend`: the simulated ACME behind the bridge's backend contract, in lockstep or paced.

:meth:`SimBackend.step` advances the machine by whole physics steps of ``step_s`` (the commands
given so far act, the next read sees the result), as a ros2_control hardware interface's
read/write cycle does: whoever owns the loop decides when time passes. Built ``paced=False`` the
machine moves only when stepped (tests, the sequencer's direct port); paced (the bridge), a thread
of its own is the driver that steps it at ``real_time_factor`` times the wall clock. When the host
cannot keep up, or stalls the process (a loaded machine), sim time runs slower or pauses instead
of jumping: one burst of steps catches up at most ``_MIN_BURST_STEPS`` steps (or a few normal
bursts at high speed-up), so the bridge never sees a gap in the samples larger than that (the
achieved factor is :attr:`SimBackend.achieved_real_time_factor`).
"""
from __future__ import annotations

import math
import threading
import time
from collections.abc import Mapping
from typing import Any

import acme_kinematics as ak

from ..backend import (Backend, BackendNotOpenError, DrillLimits, FaultInjection, ForceSample, JointGoal,
                       MachineState, MotionLimits)
from .config import SimConfig
from .plant import SimMachine

__all__ = ['SimBackend']

_MIN_TICK_S = 0.002            # wall time between bursts of steps
_MIN_BURST_STEPS = 20          # steps one burst may take to catch up after a stall of the host
_BURST_FACTOR = 4              # ... or this many times a normal burst at high speed-up


class SimBackend(Backend):
    """Backend that runs a :class:`SimMachine`, stepped by its owner or paced by the wall clock.

    Parameters
    ----------
    config : SimConfig
        The machine; a fresh machine is built at every :meth:`open`.
    geometry : acme_kinematics.Geometry, optional
        The kinematic model (default: Table 4-1): where the nose is and where its tool axis points.
    paced : bool
        True: :meth:`open` starts the driver thread that steps the machine in real time (times
        ``real_time_factor``); False: time passes only in :meth:`step`.
    """

    simulated_clock = True

    def __init__(self, config: SimConfig | None = None, geometry: ak.Geometry | None = None, paced: bool = True):
        self.config = config if config is not None else SimConfig()
        self.geometry = geometry or ak.Geometry()
        self.paced = paced
        self._lock = threading.Lock()
        self._machine: SimMachine | None = None
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._achieved_factor = 0.0

    @classmethod
    def from_params(cls, params: Mapping[str, Any], geometry: ak.Geometry | None = None) -> 'SimBackend':
        """Build from the bridge's ``sim.*`` parameters (see :meth:`SimConfig.from_params`)."""
        return cls(SimConfig.from_params(params), geometry)

    # ---------------------------------------------------------------- life cycle
    def open(self) -> None:
        """Build the machine (and, paced, start the driver thread)."""
        if self.is_open:
            return
        self._machine = SimMachine(self.config, self.geometry)
        if self.paced:
            self.start_pacing()

    def start_pacing(self) -> None:
        """Start the driver thread that steps the open machine at ``real_time_factor`` times the wall clock."""
        self._require()
        if self._thread is not None:
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name='acme-sim', daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Drill off, motion stopped, stepping thread ended."""
        machine = self._machine
        if machine is None:
            return
        with self._lock:
            try:
                machine.set_drill(False)
                machine.stop_motion()
            except Exception:  # communication loss: the devices' watchdog makes them safe
                pass
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._thread = None
        self._machine = None

    @property
    def is_open(self) -> bool:
        return self._machine is not None

    @property
    def achieved_real_time_factor(self) -> float:
        """Sim seconds per wall second over the last second or so (0 before the first)."""
        return self._achieved_factor

    @property
    def machine(self) -> SimMachine:
        """The simulated machine (ground truth for tests); raises BackendNotOpenError when closed."""
        return self._require()

    def step(self, duration_s: float = 0.0) -> int:
        """Advance the machine by whole physics steps covering ``duration_s`` (at least one); the count.

        The commands given before act during these steps; the reads after see their end.
        """
        machine = self._require()
        dt = self.config.step_s
        steps = max(1, int(math.ceil(duration_s / dt - 1e-9)))
        with self._lock:
            for _ in range(steps):
                machine.step(dt)
        return steps

    # ---------------------------------------------------------------- contract
    def now_s(self) -> float:
        machine = self._require()
        with self._lock:
            return machine.time_s

    def read_state(self) -> MachineState:
        machine = self._require()
        with self._lock:
            return machine.read_state()

    def drain_force_samples(self) -> list[ForceSample]:
        machine = self._require()
        with self._lock:
            return machine.drain_force_samples()

    def motion_limits(self) -> MotionLimits:
        """The simulated drives' limits (``SimConfig``: the thesis' speeds)."""
        c = self.config
        return MotionLimits((c.z_speed_m_s, c.xy_motor_speed_m_s, c.xy_motor_speed_m_s, c.tilt_speed_rad_s,
                             c.tilt_speed_rad_s),
                            (c.z_accel_m_s2, c.xy_motor_accel_m_s2, c.xy_motor_accel_m_s2, c.tilt_accel_rad_s2,
                             c.tilt_accel_rad_s2))

    def command_joints(self, goal: JointGoal) -> None:
        self._call('command_joints', goal)

    def stop_motion(self) -> None:
        self._call('stop_motion')

    def set_vacuum(self, on: bool) -> None:
        self._call('set_vacuum', on)

    def set_drill(self, on: bool, limits: DrillLimits | None = None) -> None:
        self._call('set_drill', on, limits)

    def clear_faults(self) -> None:
        self._call('clear_faults')

    def inject_fault(self, injection: FaultInjection) -> None:
        self._call('inject_fault', injection)

    def diagnostics(self) -> dict[str, dict[str, str]]:
        return {'sim': {'real_time_factor': f'{self.config.real_time_factor:g}',
                        'achieved_real_time_factor': f'{self._achieved_factor:.2f}'}}

    # ---------------------------------------------------------------- internals
    def _require(self) -> SimMachine:
        machine = self._machine
        if machine is None:
            raise BackendNotOpenError('sim backend is not open (configure the bridge first)')
        return machine

    def _call(self, method: str, *args) -> None:
        machine = self._require()
        with self._lock:
            getattr(machine, method)(*args)

    def _run(self) -> None:
        """The pacing driver: :meth:`step` as often as the wall clock (times the factor) says."""
        machine = self._machine
        dt = self.config.step_s
        factor = self.config.real_time_factor
        tick = max(_MIN_TICK_S, dt / factor)
        max_steps = max(_MIN_BURST_STEPS, int(math.ceil(_BURST_FACTOR * tick * factor / dt)))
        wall_anchor, sim_anchor = time.monotonic(), machine.time_s
        rate_wall, rate_sim = wall_anchor, sim_anchor
        while not self._stop.is_set():
            sim_target = sim_anchor + (time.monotonic() - wall_anchor) * factor
            steps = 0
            while machine.time_s + 0.5 * dt <= sim_target and steps < max_steps:
                steps += self.step()
            sim_now = machine.time_s
            if steps == max_steps:
                # Behind: re-anchor so that sim time pauses instead of racing to catch up.
                wall_anchor, sim_anchor = time.monotonic(), sim_now
            wall_now = time.monotonic()
            if wall_now - rate_wall >= 1.0:
                self._achieved_factor = (sim_now - rate_sim) / (wall_now - rate_wall)
                rate_wall, rate_sim = wall_now, sim_now
            self._stop.wait(tick)
