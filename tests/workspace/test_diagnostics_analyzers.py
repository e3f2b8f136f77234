"""config/diagnostics_analyzers.yaml groups exactly the statuses ACME's nodes publish, and two ACMEs keep their rows.

The statuses come from a real sim bridge and a real avc node (rclpy over DDS) in ``/acme`` and a second
bridge in ``/acme2``; the analyzers are applied as diagnostic_aggregator's GenericAnalyzer does
(diagnostic_aggregator is not on PyPI): an item matches by ``regex`` (whole name), ``expected`` or
``name`` (equal), ``startswith`` or ``find_and_remove_prefix`` (prefix), ``contains``; its output name is
the analyzer's path, then the item's name with ``/`` turned to spaces and the prefix removed.
"""
import re
import threading
import time
from pathlib import Path

import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import MultiThreadedExecutor
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter

from acme_avc.avc_node import AvcNode
from acme_hw_bridge.bridge_node import BridgeNode

ROOT = Path(__file__).resolve().parents[2]
ANALYZERS = ROOT / 'config' / 'diagnostics_analyzers.yaml'
BRIDGE_ITEMS = ('servos', 'z_actuators', 'load_cell', 'vacuum', 'tool', 'node', 'backend sim')
TIMEOUT_S = 60.0
# Starting three nodes and their discovery takes seconds, minutes on a host shared with heavy builds.
pytestmark = pytest.mark.timeout(300)


def generic_analyzers(params, path=''):
    """(output path, GenericAnalyzer parameters) of every GenericAnalyzer under an AnalyzerGroup's parameters."""
    for key, value in params.items():
        if isinstance(value, dict) and value.get('type') == 'diagnostic_aggregator/GenericAnalyzer':
            yield f'{path}/{value["path"]}', value
        elif isinstance(value, dict) and value.get('type') == 'diagnostic_aggregator/AnalyzerGroup':
            yield from generic_analyzers(value['analyzers'], f'{path}/{value["path"]}')


def _strings(analyzer, key):
    value = analyzer.get(key, [])
    return [value] if isinstance(value, str) else list(value)


def matches(analyzer, name):
    return (any(re.fullmatch(pattern, name) for pattern in _strings(analyzer, 'regex'))
            or name in _strings(analyzer, 'expected') + _strings(analyzer, 'name')
            or any(name.startswith(prefix)
                   for prefix in _strings(analyzer, 'startswith') + _strings(analyzer, 'find_and_remove_prefix'))
            or any(part in name for part in _strings(analyzer, 'contains')))


def _remove_leading_chaff(name, chaff):
    """diagnostic_aggregator's removeLeadingNameChaff: the chaff, then a ':' and spaces, after the last '/'."""
    if not chaff:
        return name
    last = name.rfind('/')
    start = name[:last] + '/'
    if name.find(chaff) == last + 1:
        name = name[:last + 1] + name[last + 1 + len(chaff):]
    if name.find(':', last) == last + 1:
        name = start + name[last + 2:]
    while name.find(' ', last) == last + 1:
        name = start + name[last + 2:]
    return name


def output_name(path, analyzer, name):
    out = f'{path}/{name.replace("/", " ")}'
    for chaff in _strings(analyzer, 'find_and_remove_prefix') + _strings(analyzer, 'remove_prefix'):
        out = _remove_leading_chaff(out, chaff.replace('/', ' '))
    return out


def test_the_model_of_the_aggregator_gives_its_documented_output():
    hokuyo = {'path': 'Hokuyo', 'find_and_remove_prefix': 'hokuyo_node'}
    assert matches(hokuyo, 'hokuyo_node: Connection Status')
    assert output_name('/Robot/Hokuyo', hokuyo, 'hokuyo_node: Connection Status') == '/Robot/Hokuyo/Connection Status'
    assert not matches({'regex': ['Joint']}, 'Joint 1') and matches({'contains': ['/left']}, '/arms/left/motor')


@pytest.fixture(scope='module')
def published():
    """{status name: hardware id} on /diagnostics from a bridge and an avc in /acme and a bridge in /acme2."""
    context = rclpy.Context()
    rclpy.init(context=context)
    sim = [Parameter('sim.real_time_factor', value=8.0), Parameter('sim.seed', value=1)]
    bridges = [BridgeNode(context=context, namespace=ns, parameter_overrides=sim) for ns in ('/acme', '/acme2')]
    avc = AvcNode(context=context, namespace='/acme', parameter_overrides=[Parameter('telemetry_rate_hz', value=50.0)])
    listener = rclpy.create_node('analyzer_test', context=context)
    names, lock, arrived = {}, threading.Lock(), threading.Event()
    wanted = {'/acme/bridge: node', '/acme2/bridge: node', '/acme/avc: vibration control'}

    def keep(message):
        with lock:
            names.update((status.name, status.hardware_id) for status in message.status)
            if wanted <= set(names):
                arrived.set()
    listener.create_subscription(DiagnosticArray, '/diagnostics', keep, 100)
    executor = MultiThreadedExecutor(num_threads=3, context=context)
    for node in (*bridges, avc, listener):
        executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        for bridge in bridges:
            assert bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
            assert bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS
        deadline = time.monotonic() + TIMEOUT_S
        while not arrived.wait(0.1) and time.monotonic() < deadline:
            pass
        with lock:
            seen = dict(names)
        assert arrived.is_set(), f'in {TIMEOUT_S} s only {sorted(seen)}'
        yield seen
    finally:
        executor.shutdown(timeout_sec=2.0)
        for node in (*bridges, avc, listener):
            node.destroy_node()
        rclpy.shutdown(context=context)
        spinner.join(timeout=5.0)


@pytest.fixture(scope='module')
def analyzers():
    document = yaml.safe_load(ANALYZERS.read_text())
    params = document['/**/analyzers']['ros__parameters']
    return list(generic_analyzers(params, '/' + params['path']))


def test_every_status_name_carries_its_namespace(published):
    for ns in ('/acme', '/acme2'):
        assert {f'{ns}/bridge: {item}' for item in BRIDGE_ITEMS} <= set(published), sorted(published)
    assert '/acme/avc: vibration control' in published
    assert all(name.startswith(('/acme/', '/acme2/')) for name in published), sorted(published)


def test_each_status_of_acme_is_in_exactly_one_analyzer_under_its_own_name(published, analyzers):
    rows = {}
    for name in (n for n in published if n.startswith('/acme/')):
        matched = [(path, analyzer) for path, analyzer in analyzers if matches(analyzer, name)]
        assert len(matched) == 1, f'{name}: matched by {[path for path, _ in matched]} (none: it goes to Other)'
        rows[name] = output_name(*matched[0], name)
    assert rows['/acme/bridge: servos'] == '/Cell/acme/Bridge/servos'
    assert rows['/acme/bridge: backend sim'] == '/Cell/acme/Bridge/backend sim'
    assert rows['/acme/avc: vibration control'] == '/Cell/acme/Vibration control/vibration control'
    assert len(set(rows.values())) == len(rows), rows


def test_every_expected_name_is_published(published, analyzers):
    expected = {name for _, analyzer in analyzers for name in _strings(analyzer, 'expected')}
    assert expected and expected <= set(published), sorted(expected - set(published))


def test_a_second_acme_gets_rows_of_its_own(published, analyzers):
    """/acme2's statuses are others than /acme's, and the /acme group takes none of them."""
    second = [name for name in published if name.startswith('/acme2/')]
    assert second and not set(second) & {n for n in published if n.startswith('/acme/')}
    assert not [name for name in second if any(matches(analyzer, name) for _, analyzer in analyzers)]
