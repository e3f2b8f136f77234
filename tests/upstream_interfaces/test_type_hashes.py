"""tf2_msgs, ur_msgs and ur_dashboard_msgs, whichever is installed (the system's, or the copies built
from src/upstream_interfaces), carry the upstream type hashes: the RIHS01 hash of every interface
equals the recorded upstream one, in the installed type descriptions and as the middleware announces it.

``upstream_type_hashes.json`` holds the hashes of the upstream definitions (ros2/geometry2 jazzy
646342c, ros-industrial/ur_msgs 2.0.0 7a496ed, UniversalRobots/Universal_Robots_ROS2_Driver jazzy
a16a268); tf2_msgs/msg/TFMessage's is also the one real Jazzy systems announce on /tf.
"""
import importlib.util
import json
import pathlib
import uuid

import pytest
import rclpy
from rclpy.node import Node

ROOT = pathlib.Path(__file__).resolve().parents[2]
UPSTREAM = json.loads((pathlib.Path(__file__).with_name('upstream_type_hashes.json')).read_text())
PACKAGES = ('tf2_msgs', 'ur_msgs', 'ur_dashboard_msgs')


def _share(package):
    """share/<package> of the prefix the package is imported from (system or venv)."""
    origin = pathlib.Path(importlib.util.find_spec(package).origin)
    return next(p for p in origin.parents if (p / 'share' / package).is_dir()) / 'share' / package


def _interfaces(package):
    directory = ROOT / 'src' / 'upstream_interfaces' / package
    return sorted(f'{package}/{path.parent.name}/{path.stem}' for path in directory.glob('*/*')
                  if path.suffix in ('.msg', '.srv', '.action'))


def test_every_vendored_interface_has_a_recorded_upstream_hash():
    vendored = [name for package in PACKAGES for name in _interfaces(package)]
    assert vendored and sorted(vendored) == sorted(UPSTREAM)


@pytest.mark.parametrize('package', PACKAGES)
def test_installed_type_hashes_equal_upstream(package):
    for name in _interfaces(package):
        kind, type_name = name.split('/')[1:]
        description = json.loads((_share(package) / kind / f'{type_name}.json').read_text())
        hashes = {entry['type_name']: entry['hash_string'] for entry in description['type_hashes']}
        assert hashes[name] == UPSTREAM[name], f'{name}: installed {hashes[name]}, upstream {UPSTREAM[name]}'


def test_the_middleware_announces_the_upstream_hashes():
    from tf2_msgs.msg import TFMessage
    from ur_dashboard_msgs.msg import RobotMode
    from ur_msgs.msg import IOStates

    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node(f'hash_probe_{uuid.uuid4().hex[:6]}', context=context)
    try:
        for msg_type, name in ((TFMessage, 'tf2_msgs/msg/TFMessage'), (IOStates, 'ur_msgs/msg/IOStates'),
                               (RobotMode, 'ur_dashboard_msgs/msg/RobotMode')):
            topic = f'/hash_probe_{uuid.uuid4().hex[:6]}'
            node.create_publisher(msg_type, topic, 1)
            (info,) = node.get_publishers_info_by_topic(topic)
            assert str(info.topic_type_hash) == UPSTREAM[name]
    finally:
        node.destroy_node()
        context.try_shutdown()
    assert UPSTREAM['tf2_msgs/msg/TFMessage'] == \
        'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'
