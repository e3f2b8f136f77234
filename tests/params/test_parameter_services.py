"""Every node's parameters over its parameter services (real rclpy over DDS, one in-process graph).

The nodes start in the namespace ``/cell_a`` with edited copies of the shipped params files
(``config/*.yaml``), as a cell starts them: each edited value must come back over the node's
``get_parameters`` (issue 23: ``avc:`` matched only ``/avc``). ``describe_parameters`` must show each
parameter's description, its hard bounds as a range, and the read-only flag; ``set_parameters``
must refuse a value outside the bounds; and a program given such a value at start ends with exit
status 2, naming it.
"""
import subprocess
import sys
import threading
import uuid
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from acme_avc.avc_node import AvcNode
from acme_description.state_publisher import StatePublisher
from acme_hw_bridge.bridge_node import BridgeNode
from acme_kinematics.kinematics_node import KinematicsNode
from acme_recorder.recorder_node import Recorder
from acme_sequencer.sequencer_node import SequencerNode

CONFIG = Path(__file__).resolve().parents[2] / 'config'
NAMESPACE = '/cell_a'
TIMEOUT_S = 20.0
#: An edit to each shipped params file: file -> (section, dotted key, value).
EDITS = {
    'bridge.yaml': [('/**/bridge', 'interlocks.max_clamp_force_n', 1400.0)],
    'serial.yaml': [('/**/bridge', 'serial.io_board.min_air_pressure_pa', 650_000.0)],
    'kinematics.yaml': [('/**', 'kinematic_model', 'gimbal'), ('/**/kinematics', 'limits.x_max_m', 0.25)],
    'sequencer.yaml': [('/**/sequencer', 'clamp_timeout_s', 6.5)],
    # The example; the feedback alone at 2 kHz paced to real time: quick to build, little CPU.
    'avc.yaml': [('/**/avc', 'telemetry_rate_hz', 7.0), ('/**/avc', 'rate_hz', 2000.0),
                 ('/**/avc', 'sim_real_time_factor', 1.0), ('/**/avc', 'controller', 'velocity_fb')],
    'description.yaml': [('/**/state_publisher', 'publish_rate_hz', 5.0)],
}
#: What each node must read back: node -> {parameter: edited value}.
EXPECTED = {
    'bridge': {'interlocks.max_clamp_force_n': 1400.0, 'serial.io_board.min_air_pressure_pa': 650_000.0},
    'kinematics': {'limits.x_max_m': 0.25, 'kinematic_model': 'gimbal'},
    'sequencer': {'clamp_timeout_s': 6.5, 'kinematic_model': 'gimbal'},
    'avc': {'telemetry_rate_hz': 7.0},
    'state_publisher': {'publish_rate_hz': 5.0, 'kinematic_model': 'gimbal'},
    'recorder': {'close_delay_s': 1.0},
}
RCLPY_OWN = {'use_sim_time', 'start_type_description_service'}


def _edited_copies(directory):
    paths = []
    for name, edits in EDITS.items():
        document = yaml.safe_load((CONFIG / name).read_text())
        for section, key, value in edits:
            *groups, leaf = key.split('.')
            target = document[section]['ros__parameters']
            for group in groups:
                target = target[group]
            assert leaf in target, f'{name}: {section} {key} is not in the shipped file'
            target[leaf] = value
        path = directory / name
        path.write_text(yaml.safe_dump(document))
        paths.append(path)
    return paths


@pytest.fixture(scope='module')
def cell(tmp_path_factory):
    """The six nodes in /cell_a with the edited files, spun in a thread; (nodes by name, probe node)."""
    directory = tmp_path_factory.mktemp('params')
    args = ['--ros-args', '-r', f'__ns:={NAMESPACE}']
    for path in _edited_copies(directory):
        args += ['--params-file', str(path)]
    args += ['-p', f'journal_dir:={directory / "journal"}', '-p', f'output_dir:={directory / "recordings"}']
    context = rclpy.Context()
    rclpy.init(context=context, args=args)
    nodes = {}
    executor = MultiThreadedExecutor(num_threads=2, context=context)
    try:
        for make in (BridgeNode, KinematicsNode, SequencerNode, AvcNode, StatePublisher, Recorder):
            node = make(context=context)
            nodes[node.get_name()] = node
            executor.add_node(node)
        probe = rclpy.create_node(f'params_probe_{uuid.uuid4().hex[:6]}', namespace='/probe', context=context,
                                  use_global_arguments=False)
        executor.add_node(probe)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        yield nodes, probe
    finally:
        executor.shutdown()
        for node in nodes.values():
            node.destroy_node()
        rclpy.shutdown(context=context)


def _answer(future):
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    assert done.wait(TIMEOUT_S), 'no answer from the parameter service'
    return future.result()


def _client(probe, node):
    client = AsyncParameterClient(probe, f'{NAMESPACE}/{node}')
    assert client.wait_for_services(timeout_sec=TIMEOUT_S), f'{NAMESPACE}/{node}: no parameter services'
    return client


@pytest.mark.parametrize('node', sorted(EXPECTED))
def test_each_node_in_a_namespace_reads_the_edited_params_file(cell, node):
    _, probe = cell
    names = sorted(EXPECTED[node])
    values = _answer(_client(probe, node).get_parameters(names)).values
    assert dict(zip(names, map(parameter_value_to_python, values))) == EXPECTED[node]


@pytest.mark.parametrize('node', sorted(EXPECTED))
def test_every_parameter_is_described(cell, node):
    _, probe = cell
    client = _client(probe, node)
    names = [n for n in _answer(client.list_parameters()).result.names if n not in RCLPY_OWN]
    assert names
    descriptors = _answer(client.describe_parameters(names)).descriptors
    undescribed = [d.name for d in descriptors if not d.description.strip()]
    assert undescribed == []


#: (node, parameter, (from, to) of its range, read-only, words of its description's source).
DESCRIBED = [
    ('bridge', 'interlocks.max_clamp_force_n', (700.0, 1500.0), False, 'Table 3-4'),
    ('bridge', 'interlocks.attach_threshold_pa', (1500.0 / (4 * 3.141592653589793 * 0.05 ** 2), 101_325.0), False,
     'thesis 3.5'),
    ('bridge', 'limits.x_max_m', (0.0, 0.302), False, 'mechanical travel'),
    ('bridge', 'serial.dynamixel.watchdog_timeout_s', (0.02, 2.54), False, 'Bus Watchdog'),
    ('bridge', 'serial.io_board.min_air_pressure_pa', (620e3, 1e6), False, '90 psi'),
    ('bridge', 'autostart', None, True, ''),
    ('kinematics', 'limits.tilt_max_rad', (0.0, 0.17453292519943295), False, 'mechanical travel'),
    ('sequencer', 'clamp_force_threshold_n', (700.0, 1500.0), False, 'Table 3-2'),
    ('avc', 'limits.peak_force_n', (0.0, 66.8), True, 'H2W'),
    ('avc', 'thesis_pp.kp_vib_kg', None, False, ''),
    ('state_publisher', 'frame_prefix', None, True, ''),
    ('recorder', 'close_delay_s', (0.0, 60.0), True, ''),
]


@pytest.mark.parametrize('node, name, span, read_only, source', DESCRIBED, ids=[f'{n}-{p}' for n, p, *_ in DESCRIBED])
def test_the_descriptor_shows_the_range_its_source_and_read_only(cell, node, name, span, read_only, source):
    _, probe = cell
    (descriptor,) = _answer(_client(probe, node).describe_parameters([name])).descriptors
    assert descriptor.read_only == read_only
    ranges = descriptor.floating_point_range or descriptor.integer_range
    if span is None:
        assert not ranges
    else:
        assert (ranges[0].from_value, ranges[0].to_value) == pytest.approx(span)
    assert source in descriptor.additional_constraints


#: (node, parameter, value refused on set, words of the reason).
REFUSED_ON_SET = [
    ('bridge', 'interlocks.max_clamp_force_n', 1e9, 'out of range'),
    ('bridge', 'interlocks.attach_threshold_pa', 1.0, 'out of range'),
    ('bridge', 'interlocks.clamp_hysteresis_n', 700.0, 'out of range'),
    ('bridge', 'interlocks.max_velocity', [0.02, 0.062, 0.062, 0.5, 0.5], 'max_velocity[0]: expected <= 0.01'),
    ('bridge', 'limits.x_max_m', 5.0, 'out of range'),
    ('bridge', 'serial.dynamixel.watchdog_timeout_s', 0.0, 'out of range'),
    ('bridge', 'serial.io_board.min_air_pressure_pa', 1.0, 'out of range'),
    ('kinematics', 'limits.x_max_m', 5.0, 'out of range'),
    ('sequencer', 'clamp_force_threshold_n', 100.0, 'out of range'),
    ('avc', 'limits.peak_force_n', 80.0, 'read-only'),
    ('avc', 'tone_ff.force_budget_rms_n', 30.0, 'out of range'),
]


@pytest.mark.parametrize('node, name, value, reason', REFUSED_ON_SET, ids=[f'{n}-{p}' for n, p, *_ in REFUSED_ON_SET])
def test_a_value_outside_the_bounds_is_refused_on_set_with_the_reason(cell, node, name, value, reason):
    nodes, probe = cell
    before = nodes[node].get_parameter(name).value
    (result,) = _answer(_client(probe, node).set_parameters([Parameter(name, value=value)])).results
    assert not result.successful and reason in result.reason, result.reason
    assert nodes[node].get_parameter(name).value == before


REFUSED_AT_START = [
    ('acme-bridge', 'interlocks.max_clamp_force_n:=1.0e9', 'interlocks.max_clamp_force_n: expected <= 1500'),
    ('acme-bridge', 'serial.io_board.min_air_pressure_pa:=1.0', 'serial.io_board.min_air_pressure_pa: expected >= 620000'),
    ('acme-kinematics', 'limits.x_max_m:=5.0', 'limits.x_max_m: expected <= 0.302'),
]


def test_a_value_outside_the_bounds_ends_the_program_at_start_naming_it():
    # The programs start together (each one's imports take seconds on a loaded host).
    started = [(program, argument, named, subprocess.Popen(
        [str(Path(sys.executable).with_name(program)), '--ros-args', '-r', f'__ns:=/refused_{uuid.uuid4().hex[:6]}',
         '-p', argument], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True))
        for program, argument, named in REFUSED_AT_START]
    try:
        for program, argument, named, process in started:
            try:
                _, stderr = process.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                pytest.fail(f'{program} -p {argument}: still running after 60 s (the value was taken)')
            assert process.returncode == 2 and named in stderr, (program, process.returncode, stderr)
    finally:
        for *_, process in started:
            if process.poll() is None:
                process.kill()
                process.wait()
