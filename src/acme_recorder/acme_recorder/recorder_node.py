"""The recorder node: the graph's topics into rosbag2/MCAP directories, one per job or on demand.

Recorded (relative names in the graph's namespace): ``robot_description`` (the URDF, so Foxglove
shows the robot), ``joint_states``, ``motor_states``, ``clamp_force``, ``clamp_wrench``, ``vacuum``,
``tool_state``, ``tcp_pose``, ``machine_state``, ``cell_handshake``, ``avc/telemetry``, the
``drill_sequence`` action's feedback and status, ``/diagnostics``, ``/rosout`` (the nodes' log),
``/tf``, ``/tf_static``, and
the job's journal records (each appended line of ``<journal_dir>/<job_id>.jsonl`` as a
``std_msgs/String`` on ``<ns>/journal``). Messages are kept as the CDR bytes received (raw
subscriptions), stamped with the node's clock (sim time under ``use_sim_time``).

``per_job: true``: a bag opens when the sequencer accepts a goal and closes ``close_delay_s``
after the goal ends (so the final handshake and status are in), named ``<job_id>-<start time>``
in ``output_dir``; the latest message of each latched topic (``/tf_static``, the handshake, the
action status) opens every bag, so each bag stands alone. ``per_job: false``: one bag from start
to stop. Topics nobody publishes are recorded once they appear (they are subscribed up front).
"""
import datetime
import json
import os
import threading
from importlib import import_module
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message

from acme_common.parameters import declare
from acme_common.settings import Bounds, ParameterSpec

from .bag import BagWriter, qos_profile_dict

__all__ = ['Recorder', 'RECORDED_TOPICS', 'message_class', 'JOURNAL_TOPIC', 'journal_records']

#: (relative or absolute topic, type, latched)
RECORDED_TOPICS = (
    ('robot_description', 'std_msgs/msg/String', True),
    ('joint_states', 'sensor_msgs/msg/JointState', False),
    ('motor_states', 'sensor_msgs/msg/JointState', False),
    ('clamp_force', 'acme_msgs/msg/ClampForce', False),
    ('clamp_wrench', 'geometry_msgs/msg/WrenchStamped', False),
    ('vacuum', 'acme_msgs/msg/VacuumState', False),
    ('tool_state', 'acme_msgs/msg/ToolState', False),
    ('tcp_pose', 'geometry_msgs/msg/PoseStamped', False),
    ('machine_state', 'acme_msgs/msg/MachineState', True),
    ('cell_handshake', 'acme_msgs/msg/CellHandshake', True),
    ('avc/telemetry', 'acme_msgs/msg/AvcTelemetry', False),
    ('drill_sequence/_action/feedback', 'acme_msgs/action/DrillSequence_FeedbackMessage', False),
    ('drill_sequence/_action/status', 'action_msgs/msg/GoalStatusArray', True),
    ('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', False),
    ('/rosout', 'rcl_interfaces/msg/Log', False),
    ('/tf', 'tf2_msgs/msg/TFMessage', False),
    ('/tf_static', 'tf2_msgs/msg/TFMessage', True),
)
JOURNAL_TOPIC = 'journal'
_ACTIVE, _TERMINAL = {1, 2, 3}, {4, 5, 6}       # action_msgs/GoalStatus: accepted, executing, canceling / done


def message_class(type_name):
    """The Python class of ``pkg/msg/Type`` or ``pkg/action/X_FeedbackMessage``."""
    package, kind, name = type_name.split('/')
    module = import_module(f'{package}.{kind}')
    if kind == 'action':
        action, _, part = name.rpartition('_')
        return getattr(getattr(module, action).Impl, part)
    return getattr(module, name)


_START = ' Read at start-up: read-only.'
#: The recorder's parameters (all read at start-up).
PARAMETERS = (
    ParameterSpec('output_dir', 'runs/recordings', 'Directory the recordings are written to.' + _START, read_only=True),
    ParameterSpec('per_job', True, 'One recording per drilling job (else one for the whole run).' + _START,
                  read_only=True),
    ParameterSpec('journal_dir', '', "The sequencer's hole journals ('' = $ACME_JOURNAL_DIR, else "
                  '~/.local/state/acme/journal).' + _START, read_only=True),
    ParameterSpec('close_delay_s', 1.0, 'A job recording closes this long after the job ends, s.' + _START,
                  Bounds(0.0, 60.0), read_only=True),
    ParameterSpec('bag_name', '', "Name of the recording with per_job false ('' = the start time)." + _START, read_only=True),
)


class Recorder(Node):
    """Raw subscriptions to :data:`RECORDED_TOPICS`, written to :class:`BagWriter` directories."""

    def __init__(self, **kwargs):
        super().__init__('recorder', **kwargs)
        values = declare(self, PARAMETERS)
        self.output_dir = Path(values['output_dir']).expanduser()
        self.per_job = values['per_job']
        self.journal_dir = Path(values['journal_dir'] or _default_journal_dir()).expanduser()
        self.close_delay_s = values['close_delay_s']
        self.bag_name = values['bag_name']
        self._lock = threading.RLock()
        self._bag = None
        self._job = None                 # dict(goal, job_id, journal, offset, started)
        self._finished_goals = set()
        self._latched = {}               # resolved topic -> last bytes
        self._close_timer = None
        self.bags = []                   # directories of closed bags
        for topic, type_name, latched in RECORDED_TOPICS:
            qos = QoSProfile(depth=1 if latched else 200, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            callback = _TopicCallback(self, type_name, latched)
            callback.topic = self.create_subscription(message_class(type_name), topic, callback, qos,
                                                      raw=True).topic_name
        self._status_class = message_class('action_msgs/msg/GoalStatusArray')
        self._status_topic = self.resolve_topic_name('drill_sequence/_action/status')
        self._handshake_class = message_class('acme_msgs/msg/CellHandshake')
        self._handshake_topic = self.resolve_topic_name('cell_handshake')
        self._journal_topic = self.resolve_topic_name(JOURNAL_TOPIC)
        self._string_class = message_class('std_msgs/msg/String')
        self.create_timer(0.25, self._poll)
        if not self.per_job:
            self._open(self.bag_name or _timestamp())
        self.get_logger().info(f'recording {"one bag per job" if self.per_job else "on demand"} into '
                               f'{self.output_dir} (journal {self.journal_dir})')

    # -- messages ---------------------------------------------------------------------------
    def _on_message(self, topic, type_name, latched, data):
        with self._lock:
            if latched:
                self._latched[topic] = (type_name, data)
            if topic == self._status_topic and self.per_job:
                self._on_status(deserialize_message(data, self._status_class))
            elif topic == self._handshake_topic and self._job is not None and self._job['job_id'] is None:
                job_id = deserialize_message(data, self._handshake_class).job_id
                if job_id:
                    self._set_job_id(job_id)
            if self._bag is not None:
                self._write(topic, type_name, data, latched)

    def _write(self, topic, type_name, data, latched=False):
        self._bag.add_topic(topic, type_name, [qos_profile_dict(transient_local=latched, depth=1 if latched else 200)])
        self._bag.write(topic, data, self.get_clock().now().nanoseconds)

    # -- jobs -------------------------------------------------------------------------------
    def _on_status(self, status_array):
        for status in status_array.status_list:
            goal = bytes(status.goal_info.goal_id.uuid)
            if status.status in _ACTIVE and goal not in self._finished_goals and self._close_timer is not None:
                self._close_timer.cancel()                     # the next job starts before the last one's bag closed
                self._close_job(self._job['goal'])
            if status.status in _ACTIVE and self._job is None and goal not in self._finished_goals:
                self._job = {'goal': goal, 'job_id': None, 'journal': None, 'offset': 0}
                self._open(f'goal-{goal.hex()[:8]}-{_timestamp()}')
            elif status.status in _TERMINAL and self._job is not None and self._job['goal'] == goal \
                    and self._close_timer is None:
                self._finished_goals.add(goal)
                self._close_timer = threading.Timer(self.close_delay_s, self._close_job, args=(goal,))
                self._close_timer.daemon = True
                self._close_timer.start()

    def _set_job_id(self, job_id):
        self._job['job_id'] = job_id
        journal = self.journal_dir / f'{job_id}.jsonl'
        self._job['journal'] = journal
        self._job['offset'] = _last_run_offset(journal)       # this run's records only (a resumed job has more)
        self._bag.custom_data['job_id'] = job_id

    def _close_job(self, goal):
        with self._lock:
            if self._job is None or self._job['goal'] != goal:
                return                                         # closed already (the next job started)
            self._close_timer = None
            self._poll_journal()
            job_id = self._job['job_id'] if self._job else None
            directory = self._close(f'{job_id}-{self._bag.directory.name.rsplit("-", 1)[-1]}' if job_id else None)
            self._job = None
            self.get_logger().info(f'job recording closed: {directory}')

    def _open(self, name):
        self._bag = BagWriter(self.output_dir / name, {'recorder': 'acme_recorder', 'namespace':
                                                       self.get_namespace()})
        for topic, (type_name, data) in self._latched.items():
            self._write(topic, type_name, data, latched=True)

    def _close(self, name=None):
        if self._bag is None:
            return None
        bag, self._bag = self._bag, None
        bag.close(name)
        self.bags.append(bag.directory)
        return bag.directory

    # -- journal, flushing ------------------------------------------------------------------
    def _poll(self):
        with self._lock:
            self._poll_journal()
            if self._bag is not None:
                self._bag.flush()

    def _poll_journal(self):
        job = self._job
        if self._bag is None or job is None or job['journal'] is None or not job['journal'].exists():
            return
        with open(job['journal'], 'rb') as stream:
            stream.seek(job['offset'])
            chunk = stream.read()
        complete = chunk[:chunk.rfind(b'\n') + 1]          # a line still being written waits
        job['offset'] += len(complete)
        for line in complete.decode(errors='replace').splitlines():
            if line.strip():
                self._write(self._journal_topic, 'std_msgs/msg/String',
                            serialize_message(self._string_class(data=line)))

    def stop(self):
        """Close the open bag (the job's, if one runs); returns the closed bags' directories."""
        with self._lock:
            if self._close_timer is not None:
                self._close_timer.cancel()
                self._close_timer = None
            if self._job is not None:
                self._close_job(self._job['goal'])     # named after its job, as when it ends on its own
            self._close()
        return list(self.bags)


class _TopicCallback:
    """A subscription callback that knows its resolved topic (rclpy passes only the message)."""

    def __init__(self, recorder, type_name, latched):
        self.recorder, self.type_name, self.latched, self.topic = recorder, type_name, latched, None

    def __call__(self, data):
        self.recorder._on_message(self.topic, self.type_name, self.latched, data)


def _last_run_offset(journal):
    """Byte offset of the journal's last "run" record (the sequencer writes one as each run starts), else its end."""
    if not journal.exists():
        return 0
    data, offset, start = journal.read_bytes(), 0, None
    for line in data.splitlines(keepends=True):
        try:
            if json.loads(line).get('event') == 'run':
                start = offset
        except ValueError:
            pass
        offset += len(line)
    return offset if start is None else start


def _timestamp():
    return datetime.datetime.now().strftime('%Y%m%dT%H%M%S%f')[:-3]


def _default_journal_dir():
    return os.environ.get('ACME_JOURNAL_DIR', '~/.local/state/acme/journal')


def journal_records(line_messages):
    """Parsed journal records of ``std_msgs/String`` journal messages (for readers of a recording)."""
    return [json.loads(m.data) for m in line_messages]
