"""The scripting API against a real graph: a non-blocking job with feedback, placement through the
handshake, a cancel that leaves the machine safe, a refused goal."""
import math
import time
import uuid
from pathlib import Path

import pytest

from acme_msgs.msg import CellHandshake
from acme_sequencer.cobot_grip import GripPublisher
from acme_sequencer.commander import AcmeCommander, TaskResult
from acme_sequencer.poses import HolePose, load_poses
from acme_sequencer.sequence import Outcome

GRID = load_poses(Path(__file__).resolve().parents[2] / 'samples' / 'grid_5x10.txt')

pytestmark = pytest.mark.timeout(60)


@pytest.fixture
def commander(graph, client, ros):
    handshakes = []
    acme = AcmeCommander(graph.namespace, node_name=f'commander_{uuid.uuid4().hex[:6]}', context=ros,
                         handshake_callback=lambda msg: handshakes.append(msg.state))
    acme.handshakes = handshakes
    assert acme.wait_until_active(20.0)
    yield acme
    acme.destroy()


def test_a_job_runs_without_blocking_and_placement_is_confirmed_on_the_handshake(commander, client):
    holes = GRID[20:22]
    phases = []
    assert commander.drill_holes(holes, f'cmd-{uuid.uuid4().hex[:6]}', drill_time_s=1.0,
                                 feedback_callback=lambda f: phases.append(f.phase))
    assert not commander.is_task_complete()          # returned at once, the job runs
    assert commander.get_result() is TaskResult.UNKNOWN
    deadline = time.monotonic() + 20.0
    while commander.get_handshake() is None or commander.get_handshake().state != CellHandshake.READY_FOR_PLACEMENT:
        assert time.monotonic() < deadline, 'no READY_FOR_PLACEMENT'
        time.sleep(0.05)
    ok, message = commander.confirm_placement()
    assert ok, message
    assert commander.wait_until_complete(40.0) is TaskResult.SUCCEEDED
    result = commander.get_job_result()
    assert [Outcome(h.outcome) for h in result.holes] == [Outcome.DRILLED] * 2
    assert {'awaiting_placement', 'clamping', 'drilling'} <= set(phases)
    assert commander.get_feedback() is not None
    assert CellHandshake.DONE in commander.handshakes
    ok, message = commander.release()
    assert not ok and 'cobot_grip' in message      # no cobot holds ACME yet: the vacuum stays on
    GripPublisher(commander.node, 'test cobot').publish(True)
    ok, message = commander.release()
    assert ok, message


def test_cancel_task_stops_the_job_safely(commander, client):
    assert commander.drill_holes(GRID[30:33], f'cmd-{uuid.uuid4().hex[:6]}', placement_confirmed=True,
                                 drill_time_s=5.0)
    deadline = time.monotonic() + 20.0
    while (commander.get_feedback() is None or commander.get_feedback().phase != 'drilling'):
        assert time.monotonic() < deadline, 'the job never drilled'
        time.sleep(0.02)
    assert commander.cancel_task()
    assert commander.wait_until_complete(20.0) is TaskResult.CANCELED
    assert client.wait_for(client.safe, 10.0), 'drill off and Z retracted after the cancel'
    outcomes = sorted(Outcome(h.outcome).name for h in commander.get_job_result().holes)
    assert outcomes == ['FAILED', 'SKIPPED', 'SKIPPED']      # the hole drilling, then the ones not reached


def test_an_unreachable_hole_fails_the_job_and_a_second_job_is_rejected_while_one_runs(commander, graph, ros):
    far = HolePose('far', (0.60, 0.25, -0.02775), 0.0, 0.0)
    assert commander.drill_holes([far], f'cmd-{uuid.uuid4().hex[:6]}', placement_confirmed=True)
    assert commander.wait_until_complete(20.0) is TaskResult.FAILED
    assert 'unreachable' in commander.get_job_result().message
    assert commander.drill_holes(GRID[40:41], f'cmd-{uuid.uuid4().hex[:6]}', placement_confirmed=True,
                                 drill_time_s=1.0)
    with pytest.raises(RuntimeError, match='still running'):
        commander.drill_holes(GRID[41:42], 'other', placement_confirmed=True)
    other = AcmeCommander(graph.namespace, node_name=f'other_{uuid.uuid4().hex[:6]}', context=ros)
    try:
        assert other.wait_until_active(20.0)
        assert not other.drill_holes(GRID[41:42], f'cmd-{uuid.uuid4().hex[:6]}', placement_confirmed=True)
        assert other.get_result() is TaskResult.REJECTED
    finally:
        other.destroy()
    assert commander.wait_until_complete(30.0) is TaskResult.SUCCEEDED
    assert math.isclose(commander.get_job_result().holes[0].drill_time, 1.0, abs_tol=0.3)


def test_task_results_have_nav2_simple_commanders_numbers():
    # nav2_simple_commander.robot_navigator.TaskResult: UNKNOWN 0, SUCCEEDED 1, CANCELED 2, FAILED 3.
    nav2 = {'UNKNOWN': 0, 'SUCCEEDED': 1, 'CANCELED': 2, 'FAILED': 3}
    assert {name: TaskResult[name].value for name in nav2} == nav2
    assert {TaskResult.REJECTED.value, TaskResult.LOST.value}.isdisjoint(nav2.values())
