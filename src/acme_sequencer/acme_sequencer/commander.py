"""A scripting API for ACME in the style of nav2_simple_commander's ``BasicNavigator``.

Non-blocking: :meth:`AcmeCommander.drill_holes` sends a job and returns at once (True if the
sequencer accepted it); the script then polls :meth:`~AcmeCommander.is_task_complete`, reads
:meth:`~AcmeCommander.get_feedback`, may :meth:`~AcmeCommander.cancel_task`, and finally asks
:meth:`~AcmeCommander.get_result`. The commander spins its own node in a background thread, so
callbacks (feedback, handshake) arrive while the script does other work::

    import rclpy
    from acme_sequencer.commander import AcmeCommander, TaskResult
    from acme_sequencer.poses import load_poses

    rclpy.init()
    acme = AcmeCommander(namespace='/acme')
    acme.wait_until_active()
    acme.drill_holes(load_poses('samples/grid_5x10.txt'), job_id='panel-17', placement_confirmed=True)
    while not acme.is_task_complete():
        feedback = acme.get_feedback()
        if feedback and feedback.clamp_force > 1400.0:
            acme.cancel_task()          # the sequencer turns the drill off and retracts Z
        time.sleep(0.1)
    print(acme.get_result(), acme.get_job_result().message)
    acme.release()                       # vacuum off once the cobot holds ACME
    acme.destroy()

BasicNavigator -> AcmeCommander: ``waitUntilNav2Active`` -> :meth:`wait_until_active`,
``goToPose``/``followWaypoints`` -> :meth:`drill_holes`, ``isTaskComplete`` ->
:meth:`is_task_complete`, ``getFeedback`` -> :meth:`get_feedback`, ``cancelTask`` ->
:meth:`cancel_task`, ``getResult`` -> :meth:`get_result`, ``destroyNode`` -> :meth:`destroy`.
Beyond it: the cell handshake (:meth:`get_handshake`, ``handshake_callback``),
:meth:`confirm_placement`, :meth:`release`, the job's per-hole result (:meth:`get_job_result`), and
:attr:`TaskResult.LOST` when the sequencer vanishes mid-job (its journal resumes the job).
"""
from enum import Enum
import threading
import time

__all__ = ['AcmeCommander', 'TaskResult']


class TaskResult(Enum):
    """How the last job ended (``UNKNOWN`` while it runs or before any).

    The first four are nav2_simple_commander's ``TaskResult`` values, so a script written for
    ``BasicNavigator`` compares the same numbers; ``REJECTED`` and ``LOST`` are ACME's own.
    """

    UNKNOWN = 0
    SUCCEEDED = 1       # every hole drilled or skipped by request
    CANCELED = 2
    FAILED = 3          # finished or aborted with a hole failed, unconfirmed or not attempted
    REJECTED = 4        # the sequencer refused the goal (another job running, unreachable holes, ...)
    LOST = 5            # the sequencer vanished before answering


# action_msgs/GoalStatus values (not imported at module level: the module imports without ROS).
_STATUS_SUCCEEDED, _STATUS_CANCELED, _STATUS_ABORTED = 4, 5, 6


class AcmeCommander:
    """A client of one ACME graph's sequencer (``<namespace>/drill_sequence`` and its services).

    Parameters
    ----------
    namespace : str
        The graph's namespace (default ``/acme``).
    node_name : str
    context : rclpy.Context, optional
        rclpy must be initialised in it (default: the global context).
    handshake_callback : callable(acme_msgs.msg.CellHandshake), optional
        Called on every cell handshake message (from the commander's spin thread).
    lost_after_s : float
        A job counts as :attr:`TaskResult.LOST` once the action server has been gone this long (wall s).
    geometry : acme_kinematics.Geometry, optional
        The graph's kinematic model, with which the holes' tilts become poses (default: the one
        ``config/kinematics.yaml`` chooses).
    """

    def __init__(self, namespace='/acme', node_name='acme_commander', context=None, handshake_callback=None,
                 lost_after_s=30.0, geometry=None):
        from rclpy.executors import MultiThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_srvs.srv import Trigger

        from acme_msgs.action import DrillSequence
        from acme_common.graph import graph_ros_args
        from acme_msgs.msg import CellHandshake

        from .action_client import LockedActionClient

        self.namespace = '/' + namespace.strip('/')
        self.geometry = geometry
        self.node = Node(node_name, cli_args=graph_ros_args([], self.namespace), context=context,
                         use_global_arguments=False)
        self._action = LockedActionClient(self.node, DrillSequence, 'drill_sequence')
        self._confirm = self.node.create_client(Trigger, 'confirm_placement')
        self._release = self.node.create_client(Trigger, 'release')
        self._trigger_request = Trigger.Request
        self._lock = threading.Lock()
        self._handle = None
        self._result_future = None
        self._feedback = None
        self._result = None
        self._task_result = TaskResult.UNKNOWN
        self._handshake = None
        self._handshake_callback = handshake_callback
        self._feedback_callback = None
        self.lost_after_s = float(lost_after_s)
        self._final_status = 0
        self._server_seen_s = time.monotonic()
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(CellHandshake, 'cell_handshake', self._on_handshake, latched)
        self._executor = MultiThreadedExecutor(num_threads=2, context=context)
        self._executor.add_node(self.node)
        self._spinner = threading.Thread(target=self._executor.spin, daemon=True, name=f'{node_name}-spin')
        self._spinner.start()

    # -- life cycle -------------------------------------------------------------------------
    def wait_until_active(self, timeout_s=30.0):
        """Block until the sequencer's action server and services are there; False after ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        if not self._action.wait_for_server(timeout_sec=timeout_s):
            return False
        return all(client.wait_for_service(timeout_sec=max(deadline - time.monotonic(), 0.1))
                   for client in (self._confirm, self._release))

    def destroy(self):
        """Stop spinning and destroy the node (a running job goes on: cancel it first if it must stop)."""
        self._executor.shutdown(timeout_sec=2.0)
        self._spinner.join(2.0)
        self.node.destroy_node()

    # -- jobs -------------------------------------------------------------------------------
    def drill_holes(self, holes, job_id, placement_confirmed=False, skip_unreachable=False,
                    clamp_force_threshold_n=0.0, drill_time_s=0.0, feedback_callback=None, timeout_s=10.0,
                    resume=False, **goal_fields):
        """Send a drilling job; True once the sequencer accepted it, False if refused or unanswered.

        Parameters
        ----------
        holes : sequence of acme_sequencer.poses.HolePose
            E.g. ``load_poses(path)``; each has ``hole_id`` and ``transform()`` (TCP pose in {0}, m).
        job_id : str
            The job (one panel drilled with one program); names its journal. A new id unless ``resume``.
        resume : bool
            Continue the unfinished job ``job_id``: holes journalled drilled are never drilled again.
        placement_confirmed : bool
            The cell has placed ACME (no wait for ``confirm_placement``).
        clamp_force_threshold_n, drill_time_s : float
            Overrides; 0 keeps the sequencer's settings.
        feedback_callback : callable(DrillSequence.Feedback), optional
        timeout_s : float
            How long to wait for the goal's acceptance (wall s).
        goal_fields
            Any other field of the ``DrillSequence`` goal (``retract``, ``program``, ``program_hash``,
            ``panel_id``, ``operator_name``, ``allow_large``); an unknown name raises TypeError.
        """
        from acme_msgs.action import DrillSequence

        from .poses import hole_message
        from .validation import MachineLimits

        goal = DrillSequence.Goal(job_id=str(job_id), skip_unreachable=bool(skip_unreachable),
                                  placement_confirmed=bool(placement_confirmed),
                                  clamp_force_threshold=float(clamp_force_threshold_n), drill_time=float(drill_time_s),
                                  resume=bool(resume))
        for name, value in goal_fields.items():
            if name not in goal.get_fields_and_field_types() or name == 'holes':
                raise TypeError(f'drill_holes: unknown goal field {name!r}; the goal has '
                                f'{sorted(goal.get_fields_and_field_types())}')
            setattr(goal, name, value)
        # The tilts as the graph's kinematic model reads them.
        geometry = self.geometry or MachineLimits.from_config().geometry
        goal.holes = [hole_message(h, geometry) for h in holes]
        with self._lock:
            if self._handle is not None and not self._job_finished():
                raise RuntimeError('a job is still running: wait for is_task_complete() or cancel_task() first')
            self._handle, self._result_future, self._feedback, self._result = None, None, None, None
            self._task_result, self._final_status = TaskResult.UNKNOWN, 0
            self._feedback_callback = feedback_callback
        sent = self._action.send_goal_async(goal, feedback_callback=self._on_feedback)
        if not _wait(sent, timeout_s) or not sent.result().accepted:
            self._task_result = TaskResult.REJECTED
            return False
        with self._lock:
            self._handle = sent.result()
            self._result_future = self._handle.get_result_async()
            self._server_seen_s = time.monotonic()
        return True

    def is_task_complete(self):
        """True once the job has ended (or none was sent); never blocks."""
        with self._lock:
            if self._handle is None:
                return True
            if self._job_finished():
                return True
            if self._action.server_is_ready():
                self._server_seen_s = time.monotonic()
            elif time.monotonic() - self._server_seen_s > self.lost_after_s:
                self._task_result = TaskResult.LOST
                self._handle, self._result_future = None, None
                return True
            return False

    def wait_until_complete(self, timeout_s=None, poll_s=0.05):
        """Block until :meth:`is_task_complete` (or ``timeout_s`` wall s); returns :meth:`get_result`."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not self.is_task_complete():
            if deadline is not None and time.monotonic() > deadline:
                break
            time.sleep(poll_s)
        return self.get_result()

    def cancel_task(self, timeout_s=5.0):
        """Ask the sequencer to cancel the job (drill off, Z retracted, the hole journalled); True if accepted.

        ``timeout_s=0`` sends the request without waiting for the answer (True once sent; e.g. from a
        signal handler).
        """
        with self._lock:
            handle = self._handle
        if handle is None:
            return False
        future = handle.cancel_goal_async()
        if timeout_s <= 0:
            return True
        return _wait(future, timeout_s) and len(future.result().goals_canceling) > 0

    def abandon_task(self):
        """Stop following the running job (its sequencer is known to be gone): :meth:`get_result` is ``LOST``."""
        with self._lock:
            if self._handle is not None and not self._job_finished():
                self._task_result = TaskResult.LOST
                self._handle, self._result_future = None, None

    def get_feedback(self):
        """The job's latest ``DrillSequence.Feedback`` (hole, phase, clamp force, times), or None."""
        return self._feedback

    def get_result(self):
        """:class:`TaskResult` of the last job (``UNKNOWN`` while it runs)."""
        self.is_task_complete()
        return self._task_result

    def get_job_result(self):
        """The last job's ``DrillSequence.Result`` (per-hole outcomes, counts, message), or None."""
        self.is_task_complete()
        return self._result

    @property
    def status(self):
        """action_msgs/GoalStatus value of the last job (0 = unknown, 2 executing, 4 succeeded, 5 canceled, 6 aborted)."""
        self.is_task_complete()
        with self._lock:
            if self._final_status or self._handle is None:
                return self._final_status
            return self._handle.status

    # -- the cell ---------------------------------------------------------------------------
    def get_handshake(self):
        """The latest ``acme_msgs/CellHandshake`` (latched: the current one even if sent earlier), or None."""
        return self._handshake

    def confirm_placement(self, timeout_s=5.0):
        """Tell the sequencer ACME is placed on the panel; ``(success, message)``."""
        return self._trigger(self._confirm, timeout_s)

    def release(self, timeout_s=5.0):
        """Vacuum off after a job (the cobot holds ACME); ``(success, message)``."""
        return self._trigger(self._release, timeout_s)

    # -- internals --------------------------------------------------------------------------
    def _job_finished(self):
        """With the lock held: True (and the result stored) once the result future is done."""
        future = self._result_future
        if future is None or not future.done():
            return False
        if self._result is None:
            response = future.result()
            self._result, self._final_status = response.result, response.status
            self._task_result = {_STATUS_SUCCEEDED: TaskResult.SUCCEEDED if response.result.success
                                 else TaskResult.FAILED,
                                 _STATUS_CANCELED: TaskResult.CANCELED}.get(response.status, TaskResult.FAILED)
        return True

    def _trigger(self, client, timeout_s):
        if not client.wait_for_service(timeout_sec=timeout_s):
            return False, f'service {client.srv_name} not available'
        future = client.call_async(self._trigger_request())
        if not _wait(future, timeout_s):
            return False, f'no answer from {client.srv_name} within {timeout_s:g} s'
        return future.result().success, future.result().message

    def _on_feedback(self, message):
        self._feedback = message.feedback
        callback = self._feedback_callback
        if callback is not None:
            callback(message.feedback)

    def _on_handshake(self, msg):
        self._handshake = msg
        if self._handshake_callback is not None:
            self._handshake_callback(msg)


def _wait(future, timeout_s):
    """Wait (wall clock) for a future completed by the spin thread."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    return done.wait(timeout_s)
