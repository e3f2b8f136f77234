"""The live control loop in a process of its own, and the ``avc`` node's side of it (no ROS here).

In ``mode: live`` the loop must not share an interpreter lock with the rclpy executor (a Python
thread next to it reached 3.6 of 5 kHz with millisecond stalls). :class:`LiveLoop` (node side)
starts ``python -m acme_avc.loop_process`` and talks to it only through one shared-memory block
(:class:`LoopChannel`): a lock-free telemetry ring (one record per period, loop -> node), a
lock-free command ring (engage, new settings, node -> loop), a heartbeat (periods done) and the
amplifier enable. The loop process (:func:`run_loop_process`) makes itself real time
(:func:`acme_avc.realtime.make_realtime`: pinned core, SCHED_FIFO, locked memory, frozen gc) and
runs :meth:`ControlLoop.run_live <acme_avc.loop.ControlLoop.run_live>`.

Identification (``acme-avc-identify --live``): an ``excitation`` command makes the loop process swap
its controller for a :class:`~acme_avc.plant_id.Excitation` (the multisine built off the real-time
path, by the same helper thread as new gains) and back; engaged, the multisine plays at the loop's
period through the supervisor, and each telemetry record carries the sample played and the
sensors as the loop read them (:func:`excitation_record` turns records into what the estimator takes).

Fail safe: a watchdog thread in the node (SCHED_FIFO, off the loop's core) checks the heartbeat
and the process. A loop that died
(any exit while it should run) or stalled (no period for ``live.stall_periods`` periods) gets the
amplifier disabled, is killed, and its fault latched (``loop_died`` / ``loop_stalled``, shown as
the supervisor reason); it restarts only on request (:meth:`LiveLoop.restart`, the node's
``avc/enable``). The amplifier enable is a word in the shared block that the node clears; in this
stand-in the simulated damper (:class:`GatedDamper`) drives no force while it is clear, on the
machine it is the amplifier's enable input, which the node drives independently of the loop.
"""
import json
import math
import mmap
import os
import queue
import signal
import subprocess
import sys
import threading
import time
import traceback
from multiprocessing import shared_memory

import numpy as np

from . import compiled, plant_id
from .closed_loop import DamperPlant
from .loop import LoopSnapshot, build_sim_loop
from .plant_set import plant_variants
from .realtime import default_cpu, make_realtime
from .settings import AvcSettings, build_controllers, build_plant
from .shm_ring import Ring, ring_bytes

__all__ = ['LiveLoop', 'LoopChannel', 'GatedDamper', 'TELEMETRY', 'OVERRAN', 'SATURATED', 'AT_STOP', 'SPINDLE_LOCKED',
           'excitation_record', 'run_loop_process']

#: One record per period, loop -> node. Times in ns (CLOCK_MONOTONIC), the rest SI. ``period``: periods
#: run before this one; ``accel_measured``, ``stroke_measured``: the sensors as the loop read them;
#: ``sample``, ``excitation``: the multisine sample an Excitation played and its force (-1, NaN: none);
#: ``control_ns``: the part of ``work_ns`` spent in the controller and the supervisor.
TELEMETRY = np.dtype([('start_ns', '<i8'), ('late_ns', '<i8'), ('work_ns', '<i8'), ('gap_ns', '<i8'),
                      ('accel', '<f8'), ('accel_uncontrolled', '<f8'), ('stroke', '<f8'), ('force', '<f8'),
                      ('force_rms', '<f8'), ('gain', '<f8'), ('spindle_hz', '<f8'), ('gravity', '<f8'),
                      ('flags', '<u8'), ('period', '<u8'), ('accel_measured', '<f8'), ('stroke_measured', '<f8'),
                      ('sample', '<i8'), ('excitation', '<f8'), ('control_ns', '<i8')])
#: flags bits of a TELEMETRY record.
OVERRAN, SATURATED, AT_STOP, SPINDLE_LOCKED = 1, 2, 4, 8
#: One JSON message, node -> loop.
COMMAND = np.dtype([('size', '<u4'), ('payload', 'S4092')])

_MAGIC = 0xAC3E_1009
# Words of the header (int64), and who writes each.
_W_MAGIC, _W_STATE, _W_PID, _W_HEARTBEAT, _W_AMPLIFIER, _W_STOP, _W_REASON_SEQ, _W_REPORT_SEQ = range(8)
STARTING, RUNNING, STOPPED, FAILED = 0, 1, 2, 3
_TEXTS = {'reason': (128, 256), 'controller': (384, 64), 'report': (448, 1536)}  # offset, size
_RINGS_AT = 2048
_COMMANDS = 16


class LoopChannel:
    """The shared-memory block between the node and its loop process (see the module docstring).

    Create it in the node (:meth:`create`), attach to it by name in the loop (:meth:`attach`).
    """

    def __init__(self, memory, buf, capacity):
        self.memory = memory  # the node's SharedMemory (owner), or None in the loop process
        self.buf = buf
        self.name = memory.name if memory is not None else None
        self.words = np.ndarray((16,), dtype='<i8', buffer=buf, offset=0)
        self.telemetry = Ring(buf, _RINGS_AT, TELEMETRY, capacity, overwrite=True)
        self.commands = Ring(buf, _RINGS_AT + ring_bytes(TELEMETRY, capacity), COMMAND, _COMMANDS, overwrite=False)

    @staticmethod
    def size(capacity):
        """Bytes of a block whose telemetry ring holds ``capacity`` periods."""
        return _RINGS_AT + ring_bytes(TELEMETRY, capacity) + ring_bytes(COMMAND, _COMMANDS)

    @classmethod
    def create(cls, capacity):
        """A new zeroed block (the node owns it and unlinks it on :meth:`close`)."""
        size = cls.size(capacity)
        memory = shared_memory.SharedMemory(create=True, size=size)
        memory.buf[:size] = bytes(size)
        channel = cls(memory, memory.buf, capacity)
        channel.words[_W_MAGIC] = _MAGIC
        return channel

    @classmethod
    def attach(cls, name, capacity):
        """The block ``name`` made by :meth:`create` (raises ValueError if it is not one).

        Mapped from /dev/shm directly: SharedMemory would register it with a resource tracker of
        this process (Python 3.11), which unlinks it when the loop exits, under the node's feet.
        """
        with open(os.path.join('/dev/shm', name.lstrip('/')), 'r+b') as stream:
            mapped = mmap.mmap(stream.fileno(), 0)
        if len(mapped) != cls.size(capacity):
            raise ValueError(f'shared memory {name!r}: {len(mapped)} bytes, {cls.size(capacity)} expected')
        channel = cls(None, memoryview(mapped), capacity)
        channel._mapped = mapped
        if channel.words[_W_MAGIC] != _MAGIC:
            raise ValueError(f'shared memory {name!r} is not an avc loop channel')
        return channel

    def set_text(self, key, text):
        """Write one of the header's texts (reason, controller, report); its sequence word says it changed."""
        offset, size = _TEXTS[key]
        data = text.encode()[:size - 1]
        self.buf[offset:offset + size] = data + bytes(size - len(data))
        if key == 'reason':
            self.words[_W_REASON_SEQ] += 1
        elif key == 'report':
            self.words[_W_REPORT_SEQ] += 1

    def text(self, key):
        """Read one of the header's texts."""
        offset, size = _TEXTS[key]
        return bytes(self.buf[offset:offset + size]).split(b'\0', 1)[0].decode(errors='replace')

    def send(self, message):
        """Queue a JSON command for the loop; False if the loop has not taken the previous ones."""
        data = json.dumps(message).encode()
        if len(data) > COMMAND['payload'].itemsize:
            raise ValueError(f'loop command of {len(data)} bytes: at most {COMMAND["payload"].itemsize}')
        return self.commands.put(len(data), data)

    def receive(self):
        """Commands queued by the node, oldest first (decoded)."""
        return [json.loads(bytes(r['payload'][:r['size']])) for r in self.commands.take()]

    def close(self):
        """Drop this side's views; the owner also unlinks the block."""
        del self.words, self.telemetry, self.commands
        if self.memory is not None:
            self.buf = None
            self.memory.close()
            self.memory.unlink()
        else:
            self.buf.release()
            self._mapped.close()


class GatedDamper(DamperPlant):
    """The simulated damper behind an amplifier whose enable is ``enable[0]`` (a shared-memory word).

    Disabled, the coil gets no current: every command is applied as 0 N. ``measured`` is the last
    :meth:`read` (what a hardware driver knows of its sensors).
    """

    enable = (1,)
    measured = (math.nan, math.nan)

    def read(self):
        """(accel_m_s2, stroke_m) as measured; kept in ``measured``."""
        self.measured = super().read()
        return self.measured

    def apply(self, command_n):
        """Apply the command if the amplifier is enabled, else 0 N."""
        return super().apply(command_n if self.enable[0] else 0.0)


# -- the loop process ------------------------------------------------------------------------------

class _StopFlag:
    """run_live's stop event: the node's stop word or a SIGTERM."""

    def __init__(self, words):
        self._words = words
        self.signalled = False

    def is_set(self):
        return self.signalled or bool(self._words[_W_STOP])


def _build_loop(settings):
    """(the model the controllers are built on, the loop on the simulated damper on ``live.sim_plant``)."""
    plant = build_plant(settings)
    kind = settings.values['controller']
    controller = build_controllers(settings, plant, kinds=(kind,))[kind]
    name = settings.values['live.sim_plant']
    hardware = plant if name == 'nominal' else next(v for v in plant_variants() if v.name == name).plant(settings.dt_s)
    return plant, build_sim_loop(settings, hardware, controller, source_type=GatedDamper)


def _excitation(settings, spec):
    """The Excitation an ``excitation`` command asks for (keys band_hz, period_s, rms_n, stroke_m)."""
    return plant_id.Excitation(plant_id.multisine(settings.dt_s, tuple(spec['band_hz']), spec['period_s'],
                                                  spec['rms_n'], spec['stroke_m']))


def excitation_record(records):
    """The telemetry records of an excitation run as the estimator's ExcitationRecord.

    A record follows its predecessor when its period number is the next one and the previous
    period did not overrun (an overrun drops the deadlines it missed: a lost period); it is at
    full gain when the supervisor applied the command whole.
    """
    period = records['period'].astype(np.int64)
    follows = np.ones(len(records), dtype=bool)
    follows[1:] = np.diff(period) == 1
    follows &= (records['flags'] & OVERRAN) == 0
    return plant_id.ExcitationRecord(records['sample'], records['excitation'] * records['gain'],
                                     records['accel_measured'], records['stroke_measured'], records['force'],
                                     follows, records['gain'] >= 1.0)


def run_loop_process(channel_name, capacity, settings):
    """Body of the loop process (:mod:`acme_avc.loop_process`): build, go real time, run until stopped.

    Returns the exit status: 0 stopped (by the node or SIGTERM), 3 the loop failed (its reason
    written to the channel first). Raises ValueError if ``channel_name`` is not a loop channel.
    """
    channel = LoopChannel.attach(channel_name, capacity)
    channel.words[_W_PID] = os.getpid()
    try:
        return _run(channel, settings)
    except Exception as error:  # reported through the channel, then the process ends: the node sees it die
        traceback.print_exc()
        channel.set_text('reason', f'loop_failed: {type(error).__name__}: {error}')
        channel.words[_W_STATE] = FAILED
        return 3


def _run(channel, settings):
    values = settings.values
    plant, loop = _build_loop(settings)
    loop.source.enable = channel.words[_W_AMPLIFIER:_W_AMPLIFIER + 1]
    supervisor, source, telemetry, words = loop.supervisor, loop.source, channel.telemetry, channel.words
    channel.set_text('controller', loop.controller.name)
    # Controllers are rebuilt from new settings by a thread started before going real time: it
    # keeps SCHED_OTHER and every core, and the loop swaps the result in at a period boundary.
    # An excitation (identification) replaces the controller until it is stopped; gains that
    # arrive meanwhile replace the controller it goes back to.
    requests = queue.SimpleQueue()

    current = [settings]
    standing = [loop.controller]

    def builder():
        while True:
            request = requests.get()
            if request is None:
                return
            what, value = request
            if what == 'settings':
                current[0] = new_settings = AvcSettings.from_flat({**current[0].values, **value})
                kind = new_settings.values['controller']
                standing[0] = build_controllers(new_settings, plant, kinds=(kind,))[kind]
                if loop.controller.name != plant_id.Excitation.name:
                    loop.replace_controller(standing[0])
                    channel.set_text('controller', kind)
            elif value is None:
                loop.replace_controller(standing[0])
                channel.set_text('controller', standing[0].name)
            else:
                try:
                    excitation = _excitation(current[0], value)
                except (KeyError, TypeError, ValueError) as error:
                    channel.set_text('controller', f'{standing[0].name} (excitation refused: {error})')
                    continue
                loop.replace_controller(excitation)
                channel.set_text('controller', excitation.name)

    threading.Thread(target=builder, name='avc_controller_builder', daemon=True).start()
    sys.setswitchinterval(5e-5)  # the builder gives the interpreter back within a fraction of a period
    stop = _StopFlag(words)
    signal.signal(signal.SIGTERM, lambda *_: setattr(stop, 'signalled', True))
    report = make_realtime(None if values['live.cpu'] < 0 else values['live.cpu'], values['live.priority'],
                           values['live.wake_latency_us'])
    channel.set_text('report', f'{report.summary()}; {compiled.describe(values["step"])}')
    reason = ['']

    def on_period(start_ns, late_ns, work_ns, gap_ns, overran):
        spindle_hz, locked = loop.spindle()
        flags = (OVERRAN if overran else 0) | (SATURATED if source.force_saturated else 0) | (
            AT_STOP if source.at_stop else 0) | (SPINDLE_LOCKED if locked else 0)
        controller = loop.controller
        accel, stroke = source.measured
        telemetry.put(start_ns, late_ns, work_ns, gap_ns, source.accel_m_s2, source.accel_uncontrolled_m_s2,
                      source.stroke_m, source.force_n, source.thermal_rms_n, supervisor.gain, spindle_hz,
                      loop.gravity_axis_m_s2, flags, loop.steps - 1, accel, stroke,
                      getattr(controller, 'sample', -1), getattr(controller, 'reference_n', math.nan), loop.control_ns)
        words[_W_HEARTBEAT] = loop.steps
        if supervisor.reason != reason[0]:
            reason[0] = supervisor.reason
            channel.set_text('reason', supervisor.reason)
        if channel.commands.pending():
            for command in channel.receive():
                if 'engage' in command:
                    loop.set_engaged(command['engage'], clear_trip=command.get('clear_trip', False))
                if 'settings' in command:
                    requests.put(('settings', command['settings']))
                if 'excitation' in command:
                    requests.put(('excitation', command['excitation']))
                if 'gravity' in command:
                    loop.set_gravity(command['gravity'])

    words[_W_STATE] = RUNNING
    try:
        loop.run_live(stop, spin_s=values['live.spin_fraction'] * settings.dt_s, on_period=on_period)
    finally:
        source.apply(0.0)
        requests.put(None)
    words[_W_STATE] = STOPPED
    return 0


# -- the node's side -------------------------------------------------------------------------------

class LiveLoop:
    """Starts, feeds, reads and watches the loop process (node side; see the module docstring).

    Offers what the node uses of a ControlLoop: :meth:`set_engaged`, :meth:`set_gravity`,
    :meth:`snapshot`, and :meth:`replace_settings` for new gains.

    Parameters
    ----------
    settings : AvcSettings
        ``mode`` is ignored (this is the live loop); ``live.*`` set the process.
    telemetry_capacity : int
        Periods the telemetry ring holds (the node must read within that time).
    on_fault : callable(reason), optional
        Called from the watchdog thread when a fault is latched.
    """

    def __init__(self, settings, telemetry_capacity=32768, on_fault=None):
        self._settings = settings
        self._capacity = int(telemetry_capacity)
        self._on_fault = on_fault
        self._dt_ns = int(round(settings.dt_s * 1e9))
        self._lock = threading.Lock()  # the node's producers (executor threads, watchdog) of commands
        self._engaged_request = (False, False)
        self._gravity = 0.0
        self.fault = ''
        self.fault_time_s = math.nan
        self.overruns = 0
        self.periods = 0
        self.lost = 0
        self.channel = None
        self._process = None
        self._watchdog = None
        self._start()

    # -- process life --------------------------------------------------------------------------------
    def _start(self):
        self.channel = LoopChannel.create(self._capacity)
        self.channel.words[_W_AMPLIFIER] = 1
        settings_json = json.dumps(self._settings.values)
        self._process = subprocess.Popen(
            [sys.executable, '-m', 'acme_avc.loop_process', '--channel', self.channel.name,
             '--capacity', str(self._capacity), '--settings', settings_json, '--parent', str(os.getpid())])
        self._closing = threading.Event()
        self._last_start_ns = None
        # The watchdog thread must get the interpreter back within a millisecond of waking.
        sys.setswitchinterval(min(sys.getswitchinterval(), 1e-3))
        self._watchdog = threading.Thread(target=self._watch, args=(self._process, self.channel, self._closing),
                                          name='avc_loop_watchdog', daemon=True)
        self._watchdog.start()

    def wait_running(self, timeout_s=None):
        """Block until the loop runs (at most ``timeout_s``, default ``live.start_timeout_s``); returns its
        real-time report. Raises RuntimeError on a fault or a time-out."""
        timeout_s = self._settings.values['live.start_timeout_s'] if timeout_s is None else timeout_s
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if self.fault:
                raise RuntimeError(f'avc loop did not start: {self.fault}')
            if self.channel.words[_W_STATE] == RUNNING and self.channel.words[_W_REPORT_SEQ]:
                return self.channel.text('report')
            time.sleep(0.01)
        raise RuntimeError(f'avc loop not running after {timeout_s} s')

    @property
    def pid(self):
        """Process id of the loop process."""
        return self._process.pid

    @property
    def amplifier_enabled(self):
        """Whether the amplifier enable is on."""
        return bool(self.channel.words[_W_AMPLIFIER])

    def _watch(self, process, channel, closing):
        """Watchdog: latch a fault when the loop dies or stalls (see the module docstring).

        An ordinary thread of a loaded process wakes tens of ms late and misses a stall that ended
        before it ran, so the watchdog takes SCHED_FIFO one below the loop, on the other cores
        (where allowed; the node's executor threads stay as they are).
        """
        values = self._settings.values
        if values['live.priority'] > 0:
            loop_cpu = default_cpu() if values['live.cpu'] < 0 else values['live.cpu']
            try:
                os.sched_setaffinity(0, (os.sched_getaffinity(0) - {loop_cpu}) or os.sched_getaffinity(0))
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(max(1, values['live.priority'] - 1)))
            except OSError:
                pass  # the loop's own report already warns that real time is refused
        stall_ns = int(values['live.stall_periods'] * self._dt_ns)
        start_deadline = time.monotonic_ns() + int(values['live.start_timeout_s'] * 1e9)
        tick_s = min(1e-3, 0.5 * stall_ns * 1e-9)
        last_beat, last_change = -1, time.monotonic_ns()
        while not closing.wait(tick_s):
            now = time.monotonic_ns()
            code = process.poll()
            if code is not None:
                if not closing.is_set():
                    reason = channel.text('reason') if channel.words[_W_STATE] == FAILED else ''
                    self._latch(f'loop_died: loop process exited with status {code}'
                                + (f' ({reason})' if reason else ''))
                return
            state = channel.words[_W_STATE]
            if state in (STOPPED, FAILED):  # left its loop by itself (a signal, an error): as good as dead
                try:
                    code = process.wait(timeout=1.0)
                except subprocess.TimeoutExpired:
                    code = 'none yet'
                reason = channel.text('reason') if state == FAILED else 'stopped without being asked'
                self._latch(f'loop_died: loop process exited with status {code} ({reason})')
                return
            if state == STARTING:
                if now > start_deadline:
                    self._latch(f'loop_stalled: loop process not running {values["live.start_timeout_s"]} s '
                                'after start')
                    return
                last_change = now
                continue
            beat = int(channel.words[_W_HEARTBEAT])
            if beat != last_beat:
                last_beat, last_change = beat, now
            elif now - last_change > stall_ns:
                self._latch(f'loop_stalled: no period for {(now - last_change) * 1e-3:.0f} us '
                            f'(limit {values["live.stall_periods"]} periods)')
                return

    def _latch(self, reason):
        """Coil off, loop killed, fault latched (first reason kept)."""
        self.channel.words[_W_AMPLIFIER] = 0
        if self._process.poll() is None:
            self._process.kill()
        if not self.fault:
            self.fault = reason
            self.fault_time_s = time.monotonic()
            if self._on_fault is not None:
                self._on_fault(reason)

    def restart(self):
        """Start a new loop process after a fault (on request only); the engagement request is kept."""
        self._stop_process()
        self.fault = ''
        self.fault_time_s = math.nan
        self._start()
        self.set_gravity(self._gravity)
        engaged, _ = self._engaged_request
        if engaged:
            self.set_engaged(True, clear_trip=True)

    def _stop_process(self):
        self._closing.set()
        channel, process = self.channel, self._process
        channel.words[_W_AMPLIFIER] = 0
        channel.words[_W_STOP] = 1
        try:
            process.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        self._watchdog.join(timeout=2.0)
        self.channel = None
        channel.close()

    def close(self):
        """Amplifier off, stop the loop process (kill it if it does not stop within 2 s), free the block."""
        if self.channel is not None:
            self._stop_process()

    # -- commands ------------------------------------------------------------------------------------
    def _send(self, message):
        with self._lock:
            if self.channel is None or not self.channel.send(message):
                raise RuntimeError('avc loop command queue full (the loop process is not taking commands)')

    def set_engaged(self, engaged, clear_trip=False):
        """Engage (ramp in) or disengage; ``clear_trip`` resets the supervisor's latched trip first."""
        self._engaged_request = (bool(engaged), bool(clear_trip))
        if not self.fault:
            self._send({'engage': bool(engaged), 'clear_trip': bool(clear_trip)})

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis (m/s^2) to the loop; False if its command queue is full (try again)."""
        self._gravity = float(gravity_axis_m_s2)
        with self._lock:
            return self.fault == '' and self.channel is not None and self.channel.send({'gravity': self._gravity})

    def start_excitation(self, band_hz, period_s, rms_n, stroke_m, timeout_s=10.0):
        """Swap the loop's controller for an Excitation of :func:`~acme_avc.plant_id.multisine`'s arguments
        (it plays once engaged); blocks until the loop has it. Raises RuntimeError if refused or not in time."""
        self._send({'excitation': {'band_hz': list(band_hz), 'period_s': period_s, 'rms_n': rms_n,
                                   'stroke_m': stroke_m}})
        self._wait_controller(lambda name: name == plant_id.Excitation.name or 'excitation refused' in name, timeout_s)
        if self.channel.text('controller') != plant_id.Excitation.name:
            raise RuntimeError(f'avc loop: {self.channel.text("controller")}')

    def stop_excitation(self, timeout_s=10.0):
        """Back to the configured controller (disengage first); blocks until the loop has it."""
        self._send({'excitation': None})
        self._wait_controller(lambda name: name != plant_id.Excitation.name, timeout_s)

    def _wait_controller(self, done, timeout_s):
        end = time.monotonic() + timeout_s
        while not done(self.channel.text('controller')):
            if self.fault or time.monotonic() > end:
                raise RuntimeError(f'avc loop did not swap its controller: {self.fault or "time-out"}')
            time.sleep(0.005)

    @property
    def reason(self):
        """The latched loop fault, else the supervisor's reason ('' while all is well)."""
        return self.fault or (self.channel.text('reason') if self.channel is not None else '')

    def replace_settings(self, settings):
        """New gains: the loop process rebuilds its controller from ``settings`` (checked by the caller).

        Only the values that changed travel (a command holds 4 kB); a restart starts from ``settings``.
        """
        changes = {name: value for name, value in settings.values.items() if self._settings.values[name] != value}
        self._settings = settings
        if changes and not self.fault:
            self._send({'settings': changes})

    # -- telemetry -----------------------------------------------------------------------------------
    def take(self):
        """Telemetry records since the last call (a TELEMETRY array); keeps the cumulative counts."""
        if self.channel is None:
            return np.zeros(0, TELEMETRY)
        records = self.channel.telemetry.take()
        self.lost = self.channel.telemetry.lost
        self.periods += len(records)
        self.overruns += int(np.count_nonzero(records['flags'] & OVERRAN))
        return records

    def snapshot(self):
        """Figures since the previous snapshot, as LoopSnapshot (supervisor: the latched loop fault first)."""
        records = self.take()
        channel = self.channel
        starts = records['start_ns']
        if self._last_start_ns is not None and len(starts):
            starts = np.concatenate(([self._last_start_ns], starts))
        if len(records):
            self._last_start_ns = int(records['start_ns'][-1])
        periods = np.diff(starts) * 1e-9
        rate = (len(periods) / periods.sum()) if len(periods) and periods.sum() > 0 else math.nan
        jitter = float(np.percentile(np.abs(periods - self._dt_ns * 1e-9), 99)) if len(periods) else math.nan
        rms = (lambda x: float(np.sqrt(np.mean(np.square(x)))) if len(x) else math.nan)
        last = records[-1] if len(records) else None
        reason = self.reason
        return LoopSnapshot(
            engaged=bool(last is not None and last['gain'] > 0.0 and not self.fault),
            controller=channel.text('controller') if channel is not None else self._settings.values['controller'],
            accel_rms_m_s2=rms(records['accel']), accel_rms_uncontrolled_m_s2=rms(records['accel_uncontrolled']),
            force_n=float(last['force']) if last is not None and not self.fault else 0.0,
            force_rms_n=float(last['force_rms']) if last is not None else math.nan,
            stroke_m=float(last['stroke']) if last is not None else math.nan,
            force_saturated=bool(np.any(records['flags'] & SATURATED)),
            stroke_at_stop=bool(np.any(records['flags'] & AT_STOP)),
            loop_rate_hz=float(rate), loop_jitter_p99_s=jitter, overruns=self.overruns, supervisor=reason,
            steps=int(channel.words[_W_HEARTBEAT]) if channel is not None else self.periods,
            spindle_frequency_hz=float(last['spindle_hz']) if last is not None else math.nan,
            spindle_locked=bool(last is not None and last['flags'] & SPINDLE_LOCKED),
            gravity_axis_m_s2=float(last['gravity']) if last is not None else math.nan)

