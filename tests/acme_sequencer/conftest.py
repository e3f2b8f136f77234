"""Fixtures for the sequencer's ROS tests: real graphs with the sim bridge, sped up.

``Graph``: a bridge process (sim backend, ``SIM_SPEED`` x real time) plus the kinematics and
sequencer nodes in this process, in a namespace of its own. ``Client``: a DrillClient plus the
bridge's services and a record of the machine (drill-on edges with the joints, the handshake).
Fixtures: ``graph`` (one per module), ``client`` (its Client, faults cleared), ``new_client``
(a Client factory for graphs started otherwise), ``sim_speed``. Every test that uses the ``ros``
context is marked ``graph`` and so is every test of PROCESS_MODULES, the others ``pure`` (pytest.ini's tiers).
"""
import os
import subprocess
import sys
import threading
import time
import uuid

import numpy as np
import pytest

from acme_common.processes import start_child

SIM_SPEED = float(os.environ.get('ACME_TEST_SIM_SPEED', '10'))


def start_bridge(namespace, speed=SIM_SPEED, log_path=None):
    """A bridge process (sim, autostart) in ``namespace``."""
    output = open(log_path, 'ab') if log_path else subprocess.DEVNULL
    # Dies with the test process, however it ends (a pytest killed by a timeout left its bridges running).
    return start_child([sys.executable, '-m', 'acme_hw_bridge.bridge_node', '--ros-args',
                        '-r', f'__ns:={namespace}', '-r', f'/clock:={namespace}/clock',
                        '-p', 'autostart:=true', '-p', f'sim.real_time_factor:={speed}'],
                       stdout=output, stderr=subprocess.STDOUT)


def stop_process(process):
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


class Graph:
    """Bridge process + in-process kinematics and sequencer nodes + a watching client."""

    def __init__(self, ros, namespace, journal_dir, log_dir, sequencer_params=None, speed=SIM_SPEED):
        from rclpy.executors import MultiThreadedExecutor
        from rclpy.parameter import Parameter

        from acme_kinematics.kinematics_node import KinematicsNode
        from acme_common.graph import graph_ros_args
        from acme_sequencer.sequencer_node import SequencerNode

        self.namespace = namespace
        self.journal_dir = journal_dir
        log_name = f'bridge{namespace.replace("/", "_")}.log'
        self.bridge = start_bridge(namespace, speed, log_path=os.path.join(log_dir, log_name))
        self.kinematics = KinematicsNode(namespace=namespace, context=ros)
        overrides = [Parameter('journal_dir', value=str(journal_dir))]
        overrides += [Parameter(k, value=v) for k, v in (sequencer_params or {}).items()]
        self.sequencer = SequencerNode(cli_args=graph_ros_args([], namespace) + ['-p', 'use_sim_time:=true'], use_global_arguments=False,
                                       parameter_overrides=overrides, context=ros)
        self.executor = MultiThreadedExecutor(num_threads=4, context=ros)
        self.executor.add_node(self.kinematics)
        self.executor.add_node(self.sequencer)
        self._spinner = threading.Thread(target=self.executor.spin, daemon=True)
        self._spinner.start()
        self.client = Client(namespace, ros)

    def close(self):
        self.client.close()
        self.executor.shutdown(timeout_sec=2.0)
        self.sequencer.destroy_node()
        self.kinematics.destroy_node()
        stop_process(self.bridge)


class Client:
    """DrillClient plus bridge services and a record of the machine (drill edges, joints, handshake)."""

    def __init__(self, namespace, context):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        from sensor_msgs.msg import JointState
        from std_srvs.srv import SetBool

        from acme_common.conversions import joint_state_to_vector
        from acme_msgs.msg import CellHandshake, ToolState
        from acme_msgs.srv import InjectFault
        from acme_sequencer.drill_client import DrillClient

        self.drill_client = DrillClient(namespace, context=context)
        node = self.drill_client.node
        self.node = node
        self._to_vector = joint_state_to_vector
        self.q = None
        self.tool = None
        self.drill_starts = []       # q at each drill-on edge
        self.highest_z_since_drill = []   # per drill-on edge: the highest d1 seen after it (retract height)
        self.handshakes = []
        self._condition = threading.Condition()
        node.create_subscription(JointState, 'motor_states', self._on_joints, qos_profile_sensor_data)
        # Reliable (the bridge publishes reliably): a dropped sample could hide a short drill-on edge.
        node.create_subscription(ToolState, 'tool_state', self._on_tool, 50)
        # Latched, and deep enough to keep every state of a quick succession (ATTACHED then DRILLING).
        latched = QoSProfile(depth=20, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(CellHandshake, 'cell_handshake', self._on_handshake, latched)
        self._inject = node.create_client(InjectFault, 'inject_fault')
        self._vacuum = node.create_client(SetBool, 'vacuum')
        self._setbool_type = SetBool
        self._injection_type = InjectFault

    def close(self):
        self.drill_client.close()

    def _on_joints(self, msg):
        with self._condition:
            self.q = self._to_vector(msg)
            if self.highest_z_since_drill:
                self.highest_z_since_drill[-1] = max(self.highest_z_since_drill[-1], float(self.q[0]))
            self._condition.notify_all()

    def _on_tool(self, msg):
        with self._condition:
            if msg.drill_on and not (self.tool is not None and self.tool.drill_on) and self.q is not None:
                self.drill_starts.append(self.q.copy())
                self.highest_z_since_drill.append(float(self.q[0]))
            self.tool = msg
            self._condition.notify_all()

    def _on_handshake(self, msg):
        with self._condition:
            self.handshakes.append((msg.state, msg.detail))
            self._condition.notify_all()

    def wait_for(self, predicate, timeout_s=10.0):
        """Wait (wall clock) until predicate() is true; returns it."""
        deadline = time.monotonic() + timeout_s
        with self._condition:
            while not predicate():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._condition.wait(min(remaining, 0.05))
        return True

    def wait_for_graph(self, timeout_s=20.0):
        """True once the sequencer's action server and the bridge's joint and tool states are here."""
        return self.drill_client.wait_for_sequencer(timeout_s) and self.wait_for(
            lambda: self.q is not None and self.tool is not None, timeout_s)

    def vacuum_off(self):
        """Release the vacuum a previous job left on (Z is retracted after every job)."""
        client = self._vacuum
        assert client.wait_for_service(timeout_sec=10.0)
        done = threading.Event()
        future = client.call_async(self._setbool_type.Request(data=False))
        future.add_done_callback(lambda _: done.set())
        assert done.wait(5.0), 'vacuum did not answer'
        assert future.result().success, future.result().message

    def inject(self, fault, target='', magnitude=0.0, delay_s=0.0):
        request = self._injection_type.Request(fault=fault, target=target, magnitude=magnitude, delay=delay_s)
        assert self._inject.wait_for_service(timeout_sec=10.0)
        done = threading.Event()
        future = self._inject.call_async(request)
        future.add_done_callback(lambda _: done.set())
        assert done.wait(5.0), 'inject_fault did not answer'
        assert future.result().success, future.result().message
        return future.result().message

    def inject_when(self, phase, index, fault, target='', magnitude=0.0, delay_s=0.0):
        """Inject ``fault`` once the job's feedback reaches ``phase`` on hole ``index`` (goal order)."""
        fired = threading.Event()

        def on_feedback(feedback):
            if not fired.is_set() and feedback.phase == phase and feedback.index == index:
                fired.set()
                threading.Thread(target=self.inject, args=(fault, target, magnitude, delay_s), daemon=True).start()
        self.drill_client.on_feedback = on_feedback
        return fired

    def safe(self):
        """Drill off and Z fully retracted, as measured."""
        return self.tool is not None and not self.tool.drill_on and self.q is not None and self.q[0] >= 0.076 - 0.001

    def drill_counts(self, holes):
        """Drill-on edges per hole (by X-Y position of the carriage within 1 mm)."""
        import acme_kinematics as ak
        counts = {}
        for hole in holes:
            q = ak.ipk(hole.transform())
            counts[hole.hole_id] = sum(1 for start in self.drill_starts
                                       if np.allclose(start[1:3], q[1:3], atol=0.001))
        return counts


#: Modules whose tests start graphs or commands in processes of their own.
PROCESS_MODULES = {'test_cell', 'test_cell_runner', 'test_curved_panel'}


def pytest_collection_modifyitems(config, items):
    """The tiers: ``graph`` for a test on a ROS context or in processes of its own, else ``pure``."""
    here = os.path.dirname(__file__)
    for item in items:
        if os.path.dirname(str(item.path)) == here:
            graph = 'ros' in item.fixturenames or item.path.stem in PROCESS_MODULES
            item.add_marker(pytest.mark.graph if graph else pytest.mark.pure)


@pytest.fixture(scope='session')
def ros():
    """A ROS context of our own (other packages' tests may hold the default one)."""
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    context.try_shutdown()


@pytest.fixture(scope='module')
def graph(ros, tmp_path_factory, request):
    """One graph per module, at the module's ``GRAPH_SIM_SPEED`` if it sets one, else ``SIM_SPEED``."""
    namespace = f'/acme_t{uuid.uuid4().hex[:6]}'
    journal_dir = tmp_path_factory.mktemp('journal')
    log_dir = tmp_path_factory.mktemp('logs')
    graph = Graph(ros, namespace, journal_dir, str(log_dir), speed=getattr(request.module, 'GRAPH_SIM_SPEED', SIM_SPEED))
    assert graph.client.wait_for_graph(), 'the graph did not come up'
    yield graph
    graph.close()


@pytest.fixture
def client(graph):
    """The graph's client with no injected fault left and a fresh record."""
    graph.client.inject('clear')
    graph.client.vacuum_off()
    graph.client.drill_starts.clear()
    graph.client.highest_z_since_drill.clear()
    graph.client.handshakes.clear()
    graph.client.drill_client.on_feedback = None
    return graph.client


@pytest.fixture
def sim_speed():
    return SIM_SPEED


@pytest.fixture
def new_client(ros):
    """``new_client(namespace) -> Client``, closed after the test."""
    clients = []

    def make(namespace):
        clients.append(Client(namespace, ros))
        return clients[-1]
    yield make
    for client in clients:
        client.close()
