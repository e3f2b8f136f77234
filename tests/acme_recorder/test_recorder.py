"""A job recorded as rosbag2/MCAP and read back by rosbags (its own MCAP reader and CDR decoder),
compared with what the graph published; the bag writer and message definitions on their own."""
import json
import threading
import time
import uuid
from pathlib import Path

import pytest
import yaml
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from rosbags.highlevel import AnyReader

from acme_description.state_publisher import StatePublisher
from acme_common.graph import graph_ros_args
from acme_msgs.msg import CellHandshake, ClampForce
from acme_recorder.bag import BagWriter
from acme_recorder.definitions import DefinitionNotFoundError, message_definition, type_hash
from acme_recorder.recorder_node import Recorder
from acme_sequencer.commander import AcmeCommander, TaskResult
from acme_sequencer.journal import HoleJournal
from acme_sequencer.poses import load_poses

GRID = load_poses(Path(__file__).resolve().parents[2] / 'samples' / 'grid_5x10.txt')
pytestmark = pytest.mark.timeout(240)
# At real time, as in the cell: in this busy test process the recorder keeps up with the 80 Hz clamp force
# there, and dropped most of it at the suite's x10 (800 samples a second of wall time).
GRAPH_SIM_SPEED = 1.0


def _read(directory):
    """{topic: [(log time ns, decoded message)]} and the metadata, through rosbags only."""
    out = {}
    with AnyReader([Path(directory)]) as reader:
        for connection, timestamp, raw in reader.messages():
            out.setdefault(connection.topic, []).append((timestamp, reader.deserialize(raw, connection.msgtype)))
        types = {c.topic: c.msgtype for c in reader.connections}
    return out, types


def test_a_job_is_recorded_and_reads_back_as_published(graph, client, ros, tmp_path):
    ns = graph.namespace
    args = graph_ros_args([], ns)
    recorder = Recorder(cli_args=args, use_global_arguments=False, context=ros, parameter_overrides=[
        Parameter('output_dir', value=str(tmp_path / 'bags')), Parameter('journal_dir', value=str(graph.journal_dir)),
        Parameter('close_delay_s', value=0.5), Parameter('use_sim_time', value=True)])
    frames = StatePublisher(cli_args=args, use_global_arguments=False, context=ros,
                            parameter_overrides=[Parameter('frame_prefix', value=f'{ns.strip("/")}_')])
    published = []
    probe = client.node.create_subscription(
        ClampForce, 'clamp_force', lambda m: published.append((m.header.stamp.sec, m.header.stamp.nanosec, m.force)),
        200)
    executor = MultiThreadedExecutor(num_threads=3, context=ros)
    executor.add_node(recorder)
    executor.add_node(frames)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    acme = AcmeCommander(ns, node_name=f'rec_{uuid.uuid4().hex[:6]}', context=ros)
    job = f'rec-{uuid.uuid4().hex[:6]}'
    try:
        assert acme.wait_until_active(20.0)
        time.sleep(0.5)                                  # the recorder's subscriptions match
        assert acme.drill_holes(GRID[5:7], job, placement_confirmed=True, drill_time_s=1.0)
        assert acme.wait_until_complete(60.0) is TaskResult.SUCCEEDED
        deadline = time.monotonic() + 10.0
        while not recorder.bags:
            assert time.monotonic() < deadline, 'the job recording did not close'
            time.sleep(0.05)
    finally:
        client.node.destroy_subscription(probe)       # the client node outlives this test
        acme.destroy()
        executor.shutdown(timeout_sec=2.0)
        spinner.join(2.0)
        recorder.destroy_node()
        frames.destroy_node()
    (bag,) = recorder.bags
    assert bag.name.startswith(job + '-') and (bag / f'{bag.name}_0.mcap').is_file()
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['storage_identifier'] == 'mcap' and metadata['custom_data']['job_id'] == job
    messages, types = _read(bag)
    expected = {f'{ns}/joint_states', f'{ns}/motor_states', f'{ns}/clamp_force', f'{ns}/vacuum', f'{ns}/tool_state',
                f'{ns}/tcp_pose', f'{ns}/cell_handshake', f'{ns}/drill_sequence/_action/feedback',
                f'{ns}/drill_sequence/_action/status', '/diagnostics', '/tf', '/tf_static', f'{ns}/journal'}
    assert expected <= set(messages), f'missing {expected - set(messages)}'
    assert types[f'{ns}/drill_sequence/_action/feedback'] == 'acme_msgs/action/DrillSequence_FeedbackMessage'
    # Recorded and published clamp-force samples agree where both saw them, and that is nearly all of them
    # (the probe and the recorder are two best-effort subscribers of one publisher; either may drop some).
    recorded = {(m.header.stamp.sec, m.header.stamp.nanosec): m.force for _, m in messages[f'{ns}/clamp_force']}
    probed = {p[:2]: p[2] for p in published}
    common = recorded.keys() & probed.keys()
    assert all(recorded[k] == probed[k] for k in common)
    window = [k for k in probed if min(recorded) <= k <= max(recorded)]
    assert len(recorded) > 20 and len(common) >= 0.8 * min(len(recorded), len(window))
    # The journal records of this run, in order, as the journal file has them.
    journal_lines = HoleJournal(graph.journal_dir, job).path.read_text().splitlines()
    assert [json.loads(m.data) for _, m in messages[f'{ns}/journal']] == [json.loads(x) for x in journal_lines]
    states = [m.state for _, m in messages[f'{ns}/cell_handshake']]
    assert CellHandshake.DRILLING in states and states[-1] == CellHandshake.DONE
    phases = {m.feedback.phase for _, m in messages[f'{ns}/drill_sequence/_action/feedback']}
    assert {'clamping', 'drilling', 'retracting'} <= phases
    assert messages[f'{ns}/drill_sequence/_action/status'][-1][1].status_list[-1].status == 4   # succeeded
    times = [t for topic in messages.values() for t, _ in topic]
    assert metadata['message_count'] == len(times)
    assert metadata['starting_time']['nanoseconds_since_epoch'] == min(times)


def test_bag_writer_refuses_an_existing_directory_and_unknown_types(tmp_path):
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String
    bag = BagWriter(tmp_path / 'b', {'job_id': 'j'})
    bag.add_topic('/chatter', 'std_msgs/msg/String')
    for i in range(3):
        bag.write('/chatter', serialize_message(String(data=f'hello {i}')), 1_000_000_000 + i)
    with pytest.raises(DefinitionNotFoundError, match='no_such_pkg/msg/Nothing'):
        bag.add_topic('/x', 'no_such_pkg/msg/Nothing')
    bag.close()
    messages, types = _read(tmp_path / 'b')
    assert [m.data for _, m in messages['/chatter']] == ['hello 0', 'hello 1', 'hello 2']
    with pytest.raises(FileExistsError):
        BagWriter(tmp_path / 'b')


def test_definitions_and_hashes_are_the_installed_ones():
    text = message_definition('acme_msgs/msg/ClampForce')
    assert 'MSG: std_msgs/Header' in text and 'MSG: builtin_interfaces/Time' in text
    # The hash the middleware announces for the type (JointState: the one every Jazzy system shows).
    assert type_hash('sensor_msgs/msg/JointState') == \
        'RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e'
    assert type_hash('acme_msgs/action/DrillSequence_FeedbackMessage').startswith('RIHS01_')
