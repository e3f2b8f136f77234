"""The panel's client of the ACME graph (rclpy): what it watches and the commands it sends.

Watches the bridge's ``motor_states``, ``clamp_force``, ``vacuum``, ``tool_state``, the AVC's
``avc/telemetry`` and the sequencer's latched ``cell_handshake``; sends jobs to the sequencer's
``drill_sequence`` action (through :class:`acme_sequencer.drill_client.DrillClient`, the client that
``acme-drill`` uses), ``confirm_placement`` and ``release``; calls the bridge's ``stop_all`` and
``home`` and jogs with its ``move_to`` action. It decides nothing about the machine: every
interlock is the bridge's and every step of a job the sequencer's.
"""
import math
import threading
import time
from collections import deque

import numpy as np

import acme_kinematics as ak
from acme_common.joints import JOINT_NAMES

__all__ = ['GraphLink', 'JOG_AXES']

#: Jog axes: the panel's names, in the order shown.
JOG_AXES = ('x', 'y', 'z', 'a', 'b')
_Z, _LA, _LB, _TILT_B, _TILT_A = range(5)
_TREND_S = 10.0
_TREND_STEP_S = 0.1


class _Source:
    """Latest message of one topic and when it came (monotonic s)."""

    def __init__(self):
        self.message = None
        self.at = None

    def set(self, message):
        self.message, self.at = message, time.monotonic()

    def age(self, now):
        return None if self.at is None else now - self.at


class GraphLink:
    """The rclpy side of the panel: one node (``hmi``) in the graph's namespace.

    Parameters
    ----------
    namespace : str
    limits : acme_kinematics.JointLimits
        The jog targets' bounds (the bridge enforces its own limits anyway).
    report_dir : Path
        Where finished jobs' reports are written (as ``acme-drill`` writes them).
    stale_after_s : float
        A topic silent this long is shown stale.
    context : rclpy Context, optional
    """

    def __init__(self, namespace, limits, report_dir, stale_after_s=1.0, context=None):
        from rcl_interfaces.srv import GetParameters
        from rclpy.action import ActionClient
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        from sensor_msgs.msg import JointState
        from std_srvs.srv import Trigger

        from acme_msgs.action import MoveTo
        from acme_msgs.msg import AvcTelemetry, CellHandshake, ClampForce, ToolState, VacuumState
        from acme_sequencer.drill_client import DrillClient

        self.limits = limits
        self.report_dir = report_dir
        self.stale_after_s = stale_after_s
        self.drill_client = DrillClient(namespace, node_name='hmi', context=context)
        self.namespace = self.drill_client.namespace
        node = self.node = self.drill_client.node
        self._sources = {name: _Source() for name in ('joints', 'clamp', 'vacuum', 'tool', 'avc', 'handshake')}
        self._trend = deque(maxlen=int(_TREND_S / _TREND_STEP_S))
        self._handshake_names = {v: k for k, v in vars(CellHandshake).items() if k.isupper() and isinstance(v, int)}
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
        # motor_states: the bridge's motor joints (joint_states carries the URDF's axis joints).
        node.create_subscription(JointState, 'motor_states', self._on_joints, qos_profile_sensor_data)
        node.create_subscription(ClampForce, 'clamp_force', self._on_clamp, qos_profile_sensor_data)
        node.create_subscription(VacuumState, 'vacuum', self._sources['vacuum'].set, 10)
        node.create_subscription(ToolState, 'tool_state', self._sources['tool'].set, 10)
        node.create_subscription(AvcTelemetry, 'avc/telemetry', self._sources['avc'].set, 10)
        node.create_subscription(CellHandshake, 'cell_handshake', self._sources['handshake'].set, latched)
        self._trigger_type = Trigger
        self._parameters_type = GetParameters
        self._sequencer_parameters = node.create_client(GetParameters, 'sequencer/get_parameters')
        self._stop_all = node.create_client(Trigger, 'stop_all')
        self._home = node.create_client(Trigger, 'home')
        self._move_type = MoveTo
        self._move = ActionClient(node, MoveTo, 'move_to')
        self._jog = None            # (axis, joint indices) while a jog goal runs
        self._jog_lock = threading.Lock()
        self.job = JobTracker()
        self.drill_client.on_feedback = self.job.on_feedback

    def close(self):
        self.drill_client.close()

    # --- what the panel shows ---------------------------------------------------------------------------

    def _on_joints(self, message):
        # Only the five motor joints (a message of any other shape is not the machine's).
        try:
            _joint_vector(message)
        except ValueError:
            return
        self._sources['joints'].set(message)

    def _on_clamp(self, message):
        self._sources['clamp'].set(message)
        now = time.monotonic()
        if not message.stale and (not self._trend or now - self._trend[-1][0] >= _TREND_STEP_S):
            self._trend.append((now, float(message.force)))

    def snapshot(self):
        """Everything the Status screen shows, JSON-ready (SI converted to the panel's mm, deg, kPa)."""
        now = time.monotonic()
        fresh = {name: source.age(now) is not None and source.age(now) <= self.stale_after_s
                 for name, source in self._sources.items()}
        message = {name: source.message for name, source in self._sources.items()}
        out = {'fresh': fresh, 'namespace': self.namespace, 'sequencer': self.drill_client.wait_for_sequencer(0.0)}
        handshake = message['handshake']
        out['handshake'] = None if handshake is None else {
            'state': self._handshake_names.get(handshake.state, str(handshake.state)), 'job_id': handshake.job_id,
            'detail': handshake.detail}
        clamp = message['clamp']
        out['clamp'] = None if clamp is None else {
            'force_n': clamp.force, 'threshold_n': clamp.threshold, 'above': clamp.above_threshold, 'stale': clamp.stale}
        # tuple() copies the deque in one C call, which the executor thread appending to it cannot
        # interleave (iterating it here did: "deque mutated during iteration" closed a tab's socket).
        out['trend'] = [[round(t - now, 2), round(f, 1)] for t, f in tuple(self._trend)]
        vacuum = message['vacuum']
        out['vacuum'] = None if vacuum is None else {
            'cups': [{'name': n, 'kpa': v / 1e3, 'attached': bool(a)}
                     for n, v, a in zip(vacuum.cup_names, vacuum.vacuum, vacuum.attached)],
            'threshold_kpa': vacuum.attach_threshold / 1e3, 'valve_open': vacuum.valve_open,
            'all_attached': vacuum.all_attached, 'stale': vacuum.stale}
        tool = message['tool']
        out['tool'] = None if tool is None else {
            'drill_on': tool.drill_on, 'feed_mm': tool.drill_feed * 1e3, 'feed_at_end': tool.feed_at_end,
            'nose_pressed': tool.nose_pressed, 'z_sync': tool.z_synchronised, 'z_sync_error_mm': tool.z_sync_error * 1e3,
            'fault': tool.fault}
        out['joints'] = self._joints_view(message['joints'])
        avc = message['avc']
        out['avc'] = None if avc is None or not fresh['avc'] else {
            'engaged': avc.engaged, 'controller': avc.controller, 'rms': avc.accel_rms, 'stroke_mm': avc.stroke * 1e3,
            'force_n': avc.force, 'supervisor': avc.supervisor}
        # The bridge's latched faults (until home finds their cause gone); the sequencer's FAULT shows in the handshake.
        out['fault'] = tool.fault if tool is not None else ''
        out['job'] = self.job.view()
        out['jogging'] = self._jog[0] if self._jog else None
        return out

    @staticmethod
    def _joints_view(joints):
        if joints is None or len(joints.position) < 5:
            return None
        q = _joint_vector(joints)
        x, y = ak.motors_to_xy(q[_LA], q[_LB])
        velocity = np.asarray(joints.velocity, dtype=float) if len(joints.velocity) >= 5 else np.zeros(5)
        return {'z_mm': q[_Z] * 1e3, 'x_mm': x * 1e3, 'y_mm': y * 1e3, 'a_deg': math.degrees(q[_TILT_A]),
                'b_deg': math.degrees(q[_TILT_B]), 'moving': bool(np.any(np.abs(velocity) > 1e-4))}

    def joints(self):
        """The latest joint vector (m, rad) or None."""
        message = self._sources['joints'].message
        return None if message is None else _joint_vector(message)

    # --- commands: each returns (ok, message) -----------------------------------------------------------

    def stop_all(self):
        """Bridge ``stop_all`` first (drill off, brake, Z up), then the running job and jog are ended."""
        ok, message = self._call(self._stop_all, 2.0)
        with self._jog_lock:
            self._jog = None
        if self.job.running:
            self.drill_client.cancel()
            message += '; job cancelled'
        return ok, message

    def home(self):
        if self.job.running:
            return False, 'a job is running (cancel it first)'
        return self._call(self._home, 60.0)

    def confirm_placement(self):
        return self.drill_client.confirm_placement()

    def release(self):
        return self.drill_client.release()

    def cancel(self):
        if not self.job.running:
            return False, 'no job running'
        self.drill_client.cancel()
        return True, 'cancel sent: the sequencer turns the drill off, retracts Z and records the hole'

    def journal_dir(self, timeout_s=2.0):
        """The sequencer's ``journal_dir`` parameter (where its jobs' journals are), or None when it does not answer.

        A relative folder is the sequencer's working directory's: the panel reads the journals where they are
        when both run on one machine from one directory (as ``acme-cell --hmi`` starts them).
        """
        client = self._sequencer_parameters
        if not client.wait_for_service(timeout_sec=timeout_s):
            return None
        done = threading.Event()
        future = client.call_async(self._parameters_type.Request(names=['journal_dir']))
        future.add_done_callback(lambda _: done.set())
        if not done.wait(timeout_s) or future.result() is None or not future.result().values:
            return None
        return future.result().values[0].string_value or None

    def start_job(self, preview, panel_id, request, operator, resume=False):
        """Send a checked program (a :class:`~acme_hmi.programs.JobPreview`) as the job of panel ``panel_id``.

        The job id is ``<program>--<panel>`` as acme-drill names it; ``resume`` continues that panel's
        unfinished job. The run goes on in a thread.
        """
        from acme_sequencer.job_naming import job_id_for
        if self.job.running:
            return False, 'a job is running'
        if not preview.ok:
            return False, f'{preview.name} has errors'
        if not self.drill_client.wait_for_sequencer(2.0):
            return False, f'no sequencer at {self.namespace}/drill_sequence'
        job_id = job_id_for(preview.program, panel_id or None)
        self.job.begin(preview, job_id, panel_id)
        identity = dict(resume=resume, program=preview.program, program_hash=preview.program_hash,
                        panel_id=panel_id, operator=operator)
        threading.Thread(target=self._run_job, args=(preview, job_id, request, identity), daemon=True).start()
        return True, f'job {job_id} sent ({len(preview.holes)} holes{", resuming" if resume else ""})'

    def _run_job(self, preview, job_id, request, identity):
        from acme_sequencer.drill_client import JobRun
        from acme_sequencer.report import write_report
        logger = self.node.get_logger()
        run = JobRun(job_id, status='ended')
        try:
            run = self.drill_client.drill(preview.poses, job_id, request=request, **identity)
        except Exception as error:      # the panel must show the end of the job whatever happened
            logger.error(f'job {job_id}: {type(error).__name__}: {error}')
            run.status = f'ended: {error}'
        finally:
            self.job.finish(run)
        if run.result is not None:      # the report after the end is shown: its plot takes a while
            stem = f'{job_id}-{time.strftime("%Y%m%dT%H%M%S")}'
            paths = write_report(self.report_dir, stem, run.rows(), run.events, run.trace, run.job_info())
            self.job.add_reports([p.name for p in paths])
            logger.info(f'job {job_id}: {run.status}; report {", ".join(str(p) for p in paths)}')

    def jog_start(self, axis, direction, speed_scale):
        """Move one axis towards its limit in ``direction`` (+1/-1) until :meth:`jog_stop`."""
        if axis not in JOG_AXES or direction not in (1, -1):
            return False, f'jog: expected an axis of {JOG_AXES} and a direction +1/-1, got {axis!r} {direction!r}'
        if not 0.0 < speed_scale <= 1.0:
            return False, f'jog: speed scale must be in (0, 1], got {speed_scale}'
        if self.job.running:
            return False, 'jog: a job is running'
        q = self.joints()
        if q is None:
            return False, 'jog: no joint states from the bridge'
        indices, target = _jog_target(q, axis, direction, self.limits)
        if not self._send_move(indices, target, speed_scale):
            return False, 'jog: no move_to action server (bridge)'
        with self._jog_lock:
            self._jog = (axis, indices)
        return True, f'jog {axis}{"+" if direction > 0 else "-"} at {speed_scale:.0%}'

    def jog_stop(self):
        """Hold where the jogged axis is now (a new goal ends the running move; Z stays where it is)."""
        with self._jog_lock:
            jog, self._jog = self._jog, None
        if jog is None:
            return True, 'not jogging'
        q = self.joints()
        if q is None or not self._send_move(jog[1], q, 1.0):
            return self.stop_all()
        return True, f'jog {jog[0]} stopped'

    def _send_move(self, indices, q_target, speed_scale):
        from sensor_msgs.msg import JointState
        if not self._move.server_is_ready():
            return False
        goal = self._move_type.Goal(mode=self._move_type.Goal.JOINT, speed_scale=float(speed_scale))
        goal.joint_target = JointState(name=[JOINT_NAMES[i] for i in indices],
                                       position=[float(q_target[i]) for i in indices])
        self._move.send_goal_async(goal)
        return True

    def _call(self, client, timeout_s):
        if not client.wait_for_service(timeout_sec=min(timeout_s, 2.0)):
            return False, f'service {client.srv_name} not available'
        done = threading.Event()
        future = client.call_async(self._trigger_type.Request())
        future.add_done_callback(lambda _: done.set())
        if not done.wait(timeout_s):
            return False, f'no answer from {client.srv_name}'
        return future.result().success, future.result().message


def _joint_vector(message):
    from acme_common.conversions import joint_state_to_vector
    return joint_state_to_vector(message)


def _jog_target(q, axis, direction, limits):
    """(joint indices, target q) of a jog of ``axis`` to its limit; X and Y move both CoreXY motors."""
    target = np.array(q, dtype=float)
    if axis == 'z':
        target[_Z] = limits.d1_max_m if direction > 0 else limits.d1_min_m
        return (_Z,), target
    if axis in ('a', 'b'):
        index = _TILT_A if axis == 'a' else _TILT_B
        target[index] = direction * limits.tilt_max_rad
        return (index,), target
    x, y = ak.motors_to_xy(q[_LA], q[_LB])
    if axis == 'x':
        x = limits.x_max_m if direction > 0 else limits.x_min_m
    else:
        y = limits.y_max_m if direction > 0 else limits.y_min_m
    target[_LA], target[_LB] = ak.xy_to_motors(x, y)
    return (_LA, _LB), target


class JobTracker:
    """The job as the panel shows it: per-hole outcome as feedback and the result arrive (thread-safe)."""

    def __init__(self):
        self._lock = threading.Lock()
        self.running = False
        self.version = 0        # of the hole list: it goes out to the pages only when this changes
        self._view = {'job_id': '', 'panel_id': '', 'program': '', 'status': 'idle', 'holes': [], 'order': [],
                      'estimate_s': 0.0, 'index': 0, 'total': 0, 'hole_id': '', 'phase': '', 'elapsed_s': 0.0,
                      'remaining_s': 0.0, 'message': '', 'reports': [], 'result': ''}

    def begin(self, preview, job_id, panel_id):
        with self._lock:
            self.running = True
            self.version += 1
            self._view.update(job_id=job_id, panel_id=panel_id, program=preview.name, status='running',
                              holes=[dict(h, outcome='', reason='', peak_clamp_force_n=None, drill_time_s=None)
                                     for h in preview.holes],
                              order=preview.order, estimate_s=preview.estimate_s, index=0, total=len(preview.holes),
                              hole_id='', phase='sent', elapsed_s=0.0, remaining_s=preview.estimate_s, message='',
                              reports=[], result='')

    def on_feedback(self, feedback):
        with self._lock:
            view = self._view
            changed = view.get('hole_id') != feedback.hole_id
            view.update(index=int(feedback.index), total=int(feedback.total), hole_id=feedback.hole_id,
                        phase=feedback.phase, elapsed_s=feedback.elapsed, remaining_s=feedback.remaining_estimate,
                        message=feedback.message)
            last = feedback.last_result
            if last.id and last.index < len(view['holes']) and not view['holes'][last.index]['outcome']:
                self._set_hole(last)
                changed = True
            if changed:
                for hole in view['holes']:
                    hole['current'] = hole['id'] == feedback.hole_id
                self.version += 1

    def _set_hole(self, result):
        from acme_sequencer.sequence import Outcome
        hole = self._view['holes'][result.index]
        hole.update(outcome=Outcome(result.outcome).name, reason=result.reason,
                    peak_clamp_force_n=result.peak_clamp_force, drill_time_s=result.drill_time)

    def add_reports(self, reports):
        with self._lock:
            self._view['reports'] = reports

    def finish(self, run):
        with self._lock:
            view = self._view
            if run.result is not None:
                for hole in run.result.holes:
                    if hole.index < len(view['holes']):
                        self._set_hole(hole)
                view['result'] = run.result.message
            elif run.rejected:
                view['result'] = ('goal rejected: another job is running, or this panel\'s job exists '
                                  '(Resume continues an unfinished one; a finished one is never reused)')
            elif run.lost:
                view['result'] = 'the sequencer vanished during the job; its journal resumes the job'
            for hole in view['holes']:
                hole['current'] = False
            view['status'] = run.status or ('rejected' if run.rejected else 'lost' if run.lost else 'ended')
            view['phase'] = view['status']
            self.running = False
            self.version += 1

    def view(self):
        """The job without its holes (they go out only when :attr:`version` changes), JSON-ready."""
        with self._lock:
            return {k: v for k, v in self._view.items() if k not in ('holes', 'order')} | {'holes_version': self.version}

    def holes(self):
        with self._lock:
            return {'version': self.version, 'holes': [dict(h) for h in self._view['holes']],
                    'order': list(self._view['order'])}
