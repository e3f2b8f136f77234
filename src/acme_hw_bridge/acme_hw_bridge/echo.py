"""`acme-echo`: print a topic of the graph as YAML, the way `ros2 topic echo` does.

ros2cli is not installable from PyPI, so this is the monitoring tool of an ACME graph::

    acme-echo                                   # list topics with their types
    acme-echo joint_states --ros-args -r __ns:=/acme
    acme-echo /acme/clamp_force --once
    acme-echo /acme/joint_states --field header.stamp

Relative names resolve in the node's namespace, as for any node. The message class is imported
from the topic's type string (``pkg/msg/Type``); messages are converted to YAML by walking
``get_fields_and_field_types()`` (rosidl_runtime_py is not on PyPI). The subscription's QoS is
adapted to the publishers' (reliable and transient-local when they all are), so latched topics
such as ``cell_handshake`` print their last message too.
"""
import array
import importlib
import sys

import numpy
import rclpy
import yaml
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

__all__ = ['import_message_type', 'message_to_dict', 'message_to_yaml', 'select_field', 'EchoNode', 'main']


def import_message_type(type_name):
    """The message class of a type string such as ``sensor_msgs/msg/JointState``.

    Raises
    ------
    ValueError
        Not of the form ``pkg/msg/Type`` (``pkg/Type`` is accepted too), or not importable.
    """
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f'message type: expected pkg/msg/Type, got {type_name!r}')
    package, kind, name = parts
    try:
        return getattr(importlib.import_module(f'{package}.{kind}'), name)
    except (ImportError, AttributeError) as error:
        raise ValueError(f'message type {type_name!r}: cannot import ({error})') from None


def message_to_dict(message):
    """Plain Python structure (dicts, lists, scalars) of a ROS message, fields in definition order."""
    if hasattr(message, 'get_fields_and_field_types'):
        return {field: (getattr(message, field)[0] if field_type == 'octet'    # a single byte: its value
                        else message_to_dict(getattr(message, field)))
                for field, field_type in message.get_fields_and_field_types().items()}
    if isinstance(message, (list, tuple)):
        return [message_to_dict(item) for item in message]
    if isinstance(message, (array.array, numpy.ndarray)):
        return message.tolist()
    if isinstance(message, numpy.generic):
        return message.item()
    if isinstance(message, bytes):
        return list(message)
    return message


def select_field(message, field_path):
    """The value at a dotted field path (``header.stamp``) of a message.

    Raises
    ------
    ValueError
        A name on the path is not a field, naming the known fields.
    """
    value = message
    for name in field_path.split('.'):
        fields = value.get_fields_and_field_types() if hasattr(value, 'get_fields_and_field_types') else {}
        if name not in fields:
            raise ValueError(f'field {field_path!r}: expected one of {sorted(fields)} at {name!r}')
        value = getattr(value, name)
    return value


def message_to_yaml(message):
    """YAML text of a message (or a field's value), in the layout of `ros2 topic echo`."""
    return _dump(message_to_dict(message))


def _dump(data):
    return yaml.dump(data, allow_unicode=True, default_flow_style=False, sort_keys=False, width=float('inf'))


class EchoNode(Node):
    """Subscribes to one topic and prints each message as a YAML document."""

    def __init__(self, topic, message_type, qos, field=None, once=False, output=sys.stdout):
        super().__init__('acme_echo', start_parameter_services=False)
        self._field = field
        self._once = once
        self._output = output
        self.done = False
        self._subscription = self.create_subscription(message_type, topic, self.message_callback, qos)

    def message_callback(self, message):
        """Print one message (or the selected field) followed by the document separator."""
        if self.done:
            return
        data = message_to_dict(select_field(message, self._field) if self._field else message)
        text = _dump(data) if isinstance(data, (dict, list)) else f'{data}\n'
        self._output.write(text + '---\n')
        self._output.flush()
        self.done = self._once


def _adapted_qos(node, topic):
    publishers = node.get_publishers_info_by_topic(topic)
    reliable = bool(publishers) and all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = bool(publishers) and all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                                       for p in publishers)
    return QoSProfile(depth=10,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def _wait_for_topic(node, topic, timeout_s):
    """The topic's type string once discovery has seen a publisher, or None after the timeout."""
    deadline = node.get_clock().now().nanoseconds + int(timeout_s * 1e9)
    while rclpy.ok():
        types = dict(node.get_topic_names_and_types())
        if topic in types and node.get_publishers_info_by_topic(topic):
            return types[topic][0]
        if node.get_clock().now().nanoseconds > deadline:
            return None
        rclpy.spin_once(node, timeout_sec=0.05)
    return None


def _parse(argv):
    parser = program_parser('acme-echo', 'acme_hw_bridge', __doc__.split('\n\n')[0],
                            {0: 'printed (or listed) what was asked', 1: 'no such topic or type',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('topic', nargs='?', help='topic to print; none: list topics with their types')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--field', help='print only this dotted field, e.g. header.stamp')
    parser.add_argument('--type', dest='message_type', help='message type (pkg/msg/Type) if not discoverable yet')
    parser.add_argument('--wait', type=float, default=10.0,
                        help='seconds to wait for the topic to appear (default 10)')
    parser.add_argument('--spin-time', type=float, default=3.0,
                        help='listing: seconds to collect discovery before printing (default 3; more on a busy host)')
    return parser.parse_args(argv)


@exits_quietly_on_closed_pipe
def main(args=None):
    """Entry point of `acme-echo`; returns the exit status."""
    argv = sys.argv if args is None else args
    options = _parse(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    try:
        lister = Node('acme_echo_discovery', start_parameter_services=False)
        if options.topic is None:
            for name, types in _discover_topics(lister, options.spin_time):
                print(f'{name} [{", ".join(types)}]')
            return 0
        topic = lister.resolve_topic_name(options.topic)
        type_name = options.message_type or _wait_for_topic(lister, topic, options.wait)
        if type_name is None:
            print(f'acme-echo: no publisher of {topic} within {options.wait} s; give --type to subscribe anyway',
                  file=sys.stderr)
            return 1
        try:
            message_type = import_message_type(type_name)
        except ValueError as error:
            print(f'acme-echo: {error}', file=sys.stderr)
            return 1
        node = EchoNode(topic, message_type, _adapted_qos(lister, topic), options.field, options.once)
        lister.destroy_node()
        while rclpy.ok() and not node.done:
            rclpy.spin_once(node, timeout_sec=0.1)
        return 0
    except ValueError as error:
        print(f'acme-echo: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 0
    finally:
        if rclpy.ok():
            rclpy.shutdown()


def _discover_topics(node, spin_time_s, settle_s=1.0):
    """Topics and types after `spin_time_s` of discovery, longer while they still change (by `settle_s`
    at a time, at most twice the spin time): other participants can take seconds to appear."""
    clock = node.get_clock()
    start = last_change = clock.now().nanoseconds
    topics = []
    while clock.now().nanoseconds - start < 2 * spin_time_s * 1e9:
        rclpy.spin_once(node, timeout_sec=0.05)
        current = sorted(node.get_topic_names_and_types())
        now = clock.now().nanoseconds
        if current != topics:
            topics, last_change = current, now
        elif now - last_change > settle_s * 1e9 and now - start > spin_time_s * 1e9:
            break
    return topics


if __name__ == '__main__':
    sys.exit(main())
