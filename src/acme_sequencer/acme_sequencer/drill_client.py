"""The sequencer's client library (rclpy): :class:`DrillClient` sends a job and records what it saw in a
:class:`JobRun` (feedback events, the clamp-force trace, the result); the exit codes of a run.

Used by ``acme-drill``, ``acme-cell``, the operator panel, the tests and the benchmarks.
"""
import math
import threading
import time
from dataclasses import dataclass, field

from acme_common.cli import EXIT_BROKEN_PIPE

from .report import HoleRow, JobInfo
from .sequence import Outcome
from .validation import JobRequest

__all__ = ['DrillClient', 'JobRun', 'DRILL_EXIT_CODES', 'EXIT_OK', 'EXIT_HOLES', 'EXIT_INPUT', 'EXIT_NO_SEQUENCER',
           'EXIT_CANCELLED']

EXIT_OK, EXIT_HOLES, EXIT_INPUT, EXIT_NO_SEQUENCER, EXIT_CANCELLED = 0, 1, 2, 3, 130
DRILL_EXIT_CODES = {
    EXIT_OK: 'every hole drilled (or skipped by request)',
    EXIT_HOLES: 'a hole failed or is unconfirmed, the job stopped, or the sequencer refused it (e.g. a finished job)',
    EXIT_INPUT: 'bad input: poses file, option, unreachable pose, settings (the message names file, line and field); '
                'no terminal to confirm on without --yes; resume not agreed; resolve refused',
    EXIT_NO_SEQUENCER: 'no sequencer, goal rejected, or the sequencer vanished',
    EXIT_CANCELLED: 'cancelled (Ctrl-C)',
    EXIT_BROKEN_PIPE: 'the reader of the output closed the pipe',
}



def _mm_deg(pose_m_rad):
    x, y, z, a, b = pose_m_rad
    return (x * 1e3, y * 1e3, z * 1e3, math.degrees(a), math.degrees(b))



@dataclass
class JobRun:
    """What the client saw of one job (times in s of the ROS/sim clock)."""

    job_id: str
    result: object = None
    status: str = ''
    events: list = field(default_factory=list)     # (t_s, phase, hole_id)
    trace: list = field(default_factory=list)      # (t_s, clamp force N)
    rejected: bool = False
    cancelled: bool = False
    lost: bool = False      # the sequencer vanished before answering (crash): see its journal
    holes: list = field(default_factory=list)      # the program's HolePose, goal order
    identity: dict = field(default_factory=dict)   # program, program_hash, panel_id, operator
    _untimed: list = field(default_factory=list, repr=False)   # (phase, hole_id) seen before any force sample

    def add_event(self, phase, hole_id):
        """A phase entered now, on the bridge's time base: the latest clamp-force sample's stamp.

        Before the first sample the phase waits for that sample's time: the client's own clock may run
        on another base (wall time against the sim's), which would make phase durations meaningless.
        """
        last = self.events[-1][1:] if self.events else (self._untimed[-1] if self._untimed else None)
        if last == (phase, hole_id):
            return
        if self.trace:
            self.events.append((self.trace[-1][0], phase, hole_id))
        else:
            self._untimed.append((phase, hole_id))

    def add_force(self, t_s, force_n):
        """A clamp-force sample (bridge time, s; N); the first one times the phases seen before it."""
        self.trace.append((t_s, force_n))
        if self._untimed:
            self.events.extend((t_s, phase, hole_id) for phase, hole_id in self._untimed)
            self._untimed.clear()

    def rows(self):
        """HoleRow per hole of the result (goal order), with the commanded and measured poses (mm, deg)."""
        if self.result is None:
            return []
        rows = []
        for h in self.result.holes:
            commanded = ()
            if h.index < len(self.holes):
                hole = self.holes[h.index]
                commanded = _mm_deg((*hole.position_m, hole.tilt_a_rad, hole.tilt_b_rad))
            rows.append(HoleRow(h.index, h.id, Outcome(h.outcome), h.reason, h.peak_clamp_force, h.drill_time,
                                commanded, _mm_deg(h.measured_pose) if len(h.measured_pose) == 5 else (),
                                h.mean_clamp_force, h.feed_end_reached, h.vibration_rms, h.avc_state, h.start_utc,
                                h.end_utc, h.normality_error, h.error_code, h.move_error_code, h.drill_error_code,
                                h.drill_inhibit))
        return rows

    def job_info(self):
        """The JobInfo of the run report."""
        result = self.result
        return JobInfo(self.job_id, self.identity.get('panel_id', ''), self.identity.get('program', ''),
                       self.identity.get('program_hash', ''), self.identity.get('operator', ''),
                       result.software_version if result else '', result.config_hash if result else '',
                       result.clamp_force_threshold if result else math.nan,
                       result.clamp_force_stop if result else math.nan, self.status)

    def exit_code(self):
        """The command's exit status for this run."""
        if self.rejected or self.lost:
            return EXIT_NO_SEQUENCER
        if self.cancelled:
            return EXIT_CANCELLED
        if self.result is None or not self.result.success:
            return EXIT_HOLES
        return EXIT_OK


class DrillClient:
    """The drill command's client of the sequencer, on :class:`acme_sequencer.commander.AcmeCommander`
    (also used by ``acme-cell``, the tests and the benchmark): one blocking :meth:`drill` that records
    what the client saw (feedback events, the clamp-force trace) in a :class:`JobRun`.

    Parameters
    ----------
    namespace : str
        The ACME graph's namespace.
    node_name : str
    geometry : acme_kinematics.Geometry, optional
        The graph's kinematic model (default: the configured one), with which the holes' tilts become poses.
    """

    def __init__(self, namespace='/acme', node_name=None, context=None, geometry=None):
        from rclpy.qos import qos_profile_sensor_data

        from acme_msgs.msg import ClampForce

        from .commander import AcmeCommander

        self.commander = AcmeCommander(namespace, node_name or f'drill_{id(self) & 0xffffff:x}', context=context,
                                       geometry=geometry)
        self.namespace = self.commander.namespace
        self.node = self.commander.node
        self._run = None
        self._lock = threading.Lock()
        self.node.create_subscription(ClampForce, 'clamp_force', self._on_clamp, qos_profile_sensor_data)
        self._abandon = threading.Event()
        self.on_feedback = None

    def close(self):
        """Stop spinning and destroy the node."""
        self.commander.destroy()

    def wait_for_sequencer(self, timeout_s=10.0):
        """True once the sequencer's drill_sequence action and services are there."""
        return self.commander.wait_until_active(timeout_s)

    def confirm_placement(self, timeout_s=5.0):
        """Call confirm_placement; returns (success, message)."""
        return self.commander.confirm_placement(timeout_s)

    def release(self, timeout_s=5.0):
        """Call release (vacuum off after a job); returns (success, message)."""
        return self.commander.release(timeout_s)

    def cancel(self):
        """Ask the sequencer to cancel the running goal (it makes the machine safe); does not wait."""
        if self.commander.cancel_task(timeout_s=0) and self._run is not None:
            self._run.cancelled = True

    def abandon(self):
        """Stop waiting for the running goal's result (e.g. the sequencer is known dead); ``drill`` returns lost."""
        self._abandon.set()

    def drill(self, holes, job_id, placement_confirmed=False, request=None, timeout_s=None, lost_after_s=30.0,
              resume=False, program='', program_hash='', panel_id='', operator='', **request_values):
        """Send a job and wait for its result.

        Parameters
        ----------
        holes : sequence of HolePose
        job_id : str
        request : JobRequest, optional
            Clamp force, drill time, retract, skip_unreachable, allow_large; or give its fields as keywords
            (``drill_time_s=1.0``).
        resume : bool
            Continue the existing unfinished job ``job_id`` (False: the job must be new).
        program, program_hash, panel_id, operator : str
            What the journal and the run report record about the job.
        timeout_s : float, optional
            Wall-clock limit; the job is cancelled when it passes.
        lost_after_s : float
            The sequencer counts as lost (``JobRun.lost``) once its action server is gone this long (wall s;
            DDS notices a killed process only after its lease, ~20 s with Fast DDS defaults).

        Returns
        -------
        JobRun
        """
        from .commander import TaskResult

        request = request or JobRequest(**request_values)
        run = JobRun(job_id, holes=list(holes), identity=dict(program=program, program_hash=program_hash,
                                                              panel_id=panel_id, operator=operator))
        self._abandon.clear()
        with self._lock:
            self._run = run
        commander = self.commander
        commander.lost_after_s = lost_after_s
        accepted = commander.drill_holes(
            holes, job_id, placement_confirmed=placement_confirmed, skip_unreachable=request.skip_unreachable,
            clamp_force_threshold_n=request.clamp_force_threshold_n, drill_time_s=request.drill_time_s,
            feedback_callback=self._on_feedback, resume=resume, retract=request.retract,
            allow_large=request.allow_large, program=program, program_hash=program_hash, panel_id=panel_id,
            operator_name=operator)
        try:
            if not accepted:
                run.rejected = True
                return run
            deadline = None if timeout_s is None else time.monotonic() + timeout_s
            while not commander.is_task_complete():
                if deadline is not None and time.monotonic() > deadline and not run.cancelled:
                    self.cancel()
                if self._abandon.is_set():
                    commander.abandon_task()
                    run.lost = True
                    return run
                time.sleep(0.1)
            if commander.get_result() is TaskResult.LOST:
                run.lost = True
                return run
            run.result = commander.get_job_result()
            status = commander.status
            run.status = {4: 'succeeded', 5: 'canceled', 6: 'aborted'}.get(status, str(status))
            run.cancelled = run.cancelled or status == 5
            return run
        finally:
            with self._lock:
                self._run = None

    def _on_clamp(self, msg):
        with self._lock:
            if self._run is not None and not msg.stale:
                self._run.add_force(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, msg.force)

    def _on_feedback(self, feedback):
        with self._lock:
            if self._run is not None:
                self._run.add_event(feedback.phase, feedback.hole_id)
        if self.on_feedback is not None:
            self.on_feedback(feedback)
