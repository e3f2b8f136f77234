"""The simulated machine's I/O board: the firmware core itself, on the sim's physics.

Every drill, Z and press decision of the simulated machine is made by ``io_board_firmware.IoBoard``
(``firmware/io_board/io_board_core.py``, the file flashed onto the board and run by the serial
emulator): the floors, the drill interlocks and their checks while the valve is open, the
on-time limit, the guarded and bounded press, the overdue load-cell stop, the safety inputs,
the watchdog. Two stand-ins meet it, as on the machine:

- ``board_pins.BoardPins``: what its pins see and drive, written and read by ``sim.plant`` each
  step (Z actuators, load cell, cup vacuum, supply air, feed-end sensor, safety inputs, valves);
- :class:`BoardLink`: the host side of the link, as the serial backend runs it: ``Configure``
  once (again after a board reboot), then one ``SetOutputs`` -> ``Status`` exchange per host
  cycle, through the host codec (``serial.io_board``); what the bridge reads of the board (valve,
  inhibit, air, guard stop, faults) comes from that ``Status``.
"""
from __future__ import annotations

import math

from .. import backend as api
from .. import io_board_firmware as fw
from ..serial import io_board as proto
from ..serial.board_faults import track_board_faults

__all__ = ['BoardLink', 'AIR_MIN_PA']

#: The minimum air the host configures (the serial backend's default; the board's floor is the same).
AIR_MIN_PA = fw.AIR_FLOOR_PA


class BoardLink:
    """The host's side of the board link, in sim time (what ``SerialBackend`` does over the port).

    Parameters
    ----------
    pins : board_pins.BoardPins
    hx711_rate_hz : int
        10 or 80.
    watchdog_timeout_s : float
        The board's watchdog (``Configure``).
    cycle_s : float
        Host cycle: one ``SetOutputs`` per cycle.
    z_stroke_m, z_max_speed_m_s : float
        Full retraction and the actuators' speed (the hold command after a reconnect).
    """

    def __init__(self, pins, hx711_rate_hz, watchdog_timeout_s, cycle_s, z_stroke_m, z_max_speed_m_s):
        self.pins = pins
        self._rate_hz, self._watchdog_s, self.cycle_s = int(hx711_rate_hz), watchdog_timeout_s, cycle_s
        self._z_stroke_m, self._z_max_speed_m_s = z_stroke_m, z_max_speed_m_s
        self.boot_count = 1
        self.board = fw.IoBoard(pins, self.boot_count, fw.RESET_POWER_ON)
        self.status: proto.Status | None = None
        self.faults: dict = {}          # ('board', BoardFault) or ('comm', 'io_board') -> api.Fault
        self.z_command = (sum(pins.z_positions_m) / len(pins.z_positions_m), 0.0, 0.0, 0.0, 0.0)
        self.drill_limits: api.DrillLimits | None = None
        self.vacuum_on = False
        self._clear = False
        self._configured = False
        self._seq = 0
        self._heartbeat = 0
        self._next_exchange_s = -math.inf

    # -- the board itself -----------------------------------------------------------------------
    def tick(self, now_s):
        """The board's own loop (the plant calls it every step)."""
        self.board.tick(_ms(now_s))

    def reboot(self):
        """Power cycle: the firmware starts again unconfigured, every output off, boot count + 1."""
        self.boot_count += 1
        self.pins.power_on()
        self.board = fw.IoBoard(self.pins, self.boot_count, fw.RESET_POWER_ON)

    # -- host side ------------------------------------------------------------------------------
    def reconnect(self):
        """After a lost link, as the serial backend reconnects: Configure again, then hold Z
        where it is (keep retracting if the board latched a fault) with the drill off."""
        self._configured = False

    def clear_faults(self):
        """The next SetOutputs asks the board to clear the faults whose cause is gone."""
        self._clear = True

    def exchange_if_due(self, now_s):
        """One host cycle when due: Configure (first, or after a reboot) or SetOutputs -> Status."""
        if now_s + 1e-9 < self._next_exchange_s:
            return
        self._next_exchange_s = now_s + self.cycle_s
        self.exchange(now_s)

    def exchange(self, now_s):
        if not self._configured:
            self._configure(now_s)
            return
        reply = self._transact(self._set_outputs(), now_s)
        if isinstance(reply, proto.Nack) and reply.reason is proto.NackReason.NOT_CONFIGURED:
            # The board restarted: comm_loss until it is configured again, at the next cycle.
            self._configured = False
            self.faults.setdefault(('comm', 'io_board'), api.Fault(
                api.FaultCode.COMM_LOSS, api.Subsystem.Z_ACTUATORS, 'io_board',
                'io_board: the board restarted (it answers "not configured"); configuring it again', now_s))
            return
        self._take_status(reply, now_s)

    def _configure(self, now_s):
        ack = self._transact(proto.Configure(self._next_seq(), self._rate_hz, self._watchdog_s, AIR_MIN_PA), now_s)
        if not isinstance(ack, proto.ConfigAck):
            raise api.BackendError(f'sim I/O board refused Configure: {ack}')
        self._configured = True
        # As the serial backend reconnects: drill off, Z held where it is (retracting after a fault).
        self.drill_limits = None
        self._take_status(self._transact(self._set_outputs(z_command=(self._z_stroke_m, 0.0, 0.0, 0.0, 0.0)),
                                         now_s), now_s)
        hold_m = self._z_stroke_m if self.status.fault != proto.BoardFault.NONE else \
            sum(self.status.z_positions_m) / len(self.status.z_positions_m)
        self.z_command = (hold_m, self._z_max_speed_m_s, 0.0, 0.0, 0.0)

    def _set_outputs(self, z_command=None):
        target_m, speed_m_s, guard_n, peak_n, stiffness = z_command or self.z_command
        self._heartbeat = (self._heartbeat + 1) & 0xFFFF
        limits = self.drill_limits
        clear, self._clear = self._clear, False
        return proto.SetOutputs(
            self._next_seq(), target_m, speed_m_s, guard_n, drill_valve=limits is not None,
            vacuum_valve=self.vacuum_on, clear_fault=clear, z_peak_force_n=peak_n, contact_stiffness_n_per_m=stiffness,
            heartbeat=self._heartbeat, drill_max_on_s=limits.max_on_s if limits else 0.0,
            drill_min_clamp_n=limits.min_clamp_force_n if limits else 0.0,
            drill_hold_clamp_n=limits.hold_clamp_force_n if limits else 0.0,
            drill_min_vacuum_pa=limits.min_vacuum_pa if limits else 0.0)

    def _take_status(self, status, now_s):
        if not isinstance(status, proto.Status):
            raise api.BackendError(f'sim I/O board answered SetOutputs with {status}')
        self.status = status
        self.faults.pop(('comm', 'io_board'), None)
        if status.fault != proto.BoardFault.NONE:
            self.drill_limits = None     # the board closed the valve: clearing the fault must not reopen it
        track_board_faults(self.faults, status.fault, now_s)

    def _transact(self, message, now_s):
        replies = proto.Framer().feed(self.board.feed(proto.encode(message), _ms(now_s)))
        if len(replies) != 1 or replies[0].seq != message.seq:
            raise api.BackendError(f'sim I/O board: expected one reply to seq {message.seq}, got {replies}')
        return replies[0]

    def _next_seq(self):
        self._seq = (self._seq + 1) & 0xFF
        return self._seq


def _ms(seconds):
    """The board's monotonic millisecond count (sim time; the epsilon keeps k x 2.5 ms on its ms)."""
    return int(seconds * 1000.0 + 1e-6)
