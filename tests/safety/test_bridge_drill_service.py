"""Hazards of the `drill` service (issue 20), the ROS contract on the sim: it can no longer switch the drill
on (a client that did and fell silent left it on for 30 s), and switching it off mid-hole ends the Drill
goal as failed (it used to end successful, the hole recorded drilled)."""
import pytest

from acme_msgs.action import Drill

from tests.acme_hw_bridge.test_bridge_node import Graph, _wait_future


@pytest.fixture
def graph():
    g = Graph({})
    yield g
    g.close()


def test_the_drill_service_never_switches_the_drill_on(graph):
    graph.attach()
    graph.press()
    response = graph.set_bool('drill', True)
    assert not response.success and 'drill action' in response.message
    graph.wait_for(lambda: graph.machine.read_state().stamp_s > 0.0, 'a tick')
    assert not graph.machine.read_state().tool.drill_on


def test_switching_the_drill_off_mid_hole_fails_the_goal_stopped(graph):
    graph.attach()
    graph.press()
    handle = graph.send_drill(duration=2.0)
    graph.wait_for(lambda: graph.machine.read_state().tool.drill_on, 'drilling')
    assert graph.set_bool('drill', False).success
    result = _wait_future(handle.get_result_async(), 'drill result').result
    assert not result.success and result.error_code == Drill.Result.STOPPED, result.message
    assert result.drill_time < 2.0
    assert not graph.machine.read_state().tool.drill_on
