"""acme-echo through real rclpy: publishers in this process, acme-echo in subprocesses.

The subprocesses run concurrently (discovery dominates their run time) and each test checks one.
"""
import math
import os
import subprocess
import sys
import threading

import pytest
import rclpy
import yaml
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from acme_hw_bridge.echo import import_message_type, message_to_dict, message_to_yaml, select_field

NAMESPACE = f'/echo_test_{os.getpid()}'
RUNS = {
    'once': [f'{NAMESPACE}/joint_states', '--once'],
    'relative_field': ['joint_states', '--once', '--field', 'header.stamp', '--ros-args', '-r', f'__ns:={NAMESPACE}'],
    'latched': [f'{NAMESPACE}/cell_handshake', '--once'],
    'list': ['--spin-time', '5'],
}


@pytest.fixture(scope='module')
def echoed():
    """Publish a JointState at 20 Hz and a latched CellHandshake; run every acme-echo of RUNS against them."""
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('echo_test_publisher', namespace=NAMESPACE, context=context)
    joint_states = node.create_publisher(JointState, 'joint_states', 10)
    message = JointState(name=['acme_z', 'acme_tilt_a'], position=[0.076, -0.01], velocity=[0.0, math.nan])
    message.header.frame_id = 'acme_base'
    message.header.stamp.sec = 42
    node.create_timer(0.05, lambda: joint_states.publish(message))
    handshake_type = import_message_type('acme_msgs/msg/CellHandshake')
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    handshake = node.create_publisher(handshake_type, 'cell_handshake', latched)
    handshake.publish(handshake_type(state=handshake_type.READY_FOR_PLACEMENT, job_id='job-7', detail='homed'))
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        processes = {name: subprocess.Popen([sys.executable, '-m', 'acme_hw_bridge.echo', *args],
                                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                     for name, args in RUNS.items()}
        results = {}
        for name, process in processes.items():
            stdout, stderr = process.communicate(timeout=30)
            results[name] = (process.returncode, stdout, stderr)
        yield results
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        spinner.join(timeout=5)


def test_once_prints_one_message_as_yaml(echoed):
    returncode, stdout, stderr = echoed['once']
    assert returncode == 0, stderr
    assert stdout.endswith('---\n') and stdout.count('---') == 1
    document, = [d for d in yaml.safe_load_all(stdout) if d is not None]
    assert document['header'] == {'stamp': {'sec': 42, 'nanosec': 0}, 'frame_id': 'acme_base'}
    assert document['name'] == ['acme_z', 'acme_tilt_a'] and document['position'] == [0.076, -0.01]
    assert document['velocity'][0] == 0.0 and math.isnan(document['velocity'][1]) and document['effort'] == []


def test_relative_names_resolve_in_the_namespace_and_field_selects(echoed):
    returncode, stdout, stderr = echoed['relative_field']
    assert returncode == 0, stderr
    assert stdout == 'sec: 42\nnanosec: 0\n---\n'


def test_latched_topic_prints_its_last_message(echoed):
    returncode, stdout, stderr = echoed['latched']
    assert returncode == 0, stderr
    document = yaml.safe_load(stdout.split('---')[0])
    assert (document['state'], document['job_id'], document['detail']) == (1, 'job-7', 'homed')


def test_without_a_topic_lists_topics_with_types(echoed):
    returncode, stdout, stderr = echoed['list']
    assert returncode == 0, stderr
    assert f'{NAMESPACE}/joint_states [sensor_msgs/msg/JointState]' in stdout.splitlines()
    assert f'{NAMESPACE}/cell_handshake [acme_msgs/msg/CellHandshake]' in stdout.splitlines()


@pytest.mark.parametrize('type_name, error', [
    ('JointState', r"expected pkg/msg/Type, got 'JointState'"),
    ('sensor_msgs/msg/NoSuchType', r"'sensor_msgs/msg/NoSuchType': cannot import"),
    ('no_such_pkg/msg/Type', r"'no_such_pkg/msg/Type': cannot import"),
])
def test_import_message_type_refuses_bad_type_names(type_name, error):
    with pytest.raises(ValueError, match=error):
        import_message_type(type_name)


def test_select_field_refuses_an_unknown_field_naming_the_known_ones():
    with pytest.raises(ValueError, match=r"field 'header.stmp': expected one of \['frame_id', 'stamp'\] at 'stmp'"):
        select_field(JointState(), 'header.stmp')


def test_message_to_yaml_keeps_field_order_and_nests_messages():
    message = import_message_type('diagnostic_msgs/msg/DiagnosticArray')()
    status = import_message_type('diagnostic_msgs/DiagnosticStatus')(level=b'\x01', name='servos', message='stale')
    message.status.append(status)
    data = message_to_dict(message)
    assert list(data) == ['header', 'status'] and data['status'][0]['level'] == 1      # a byte as its value
    assert message_to_yaml(select_field(message, 'header.stamp')) == 'sec: 0\nnanosec: 0\n'
