"""Graph arguments: every node of a graph in its namespace, with the clock remapped into it."""
from acme_common.graph import graph_ros_args


def test_namespace_and_clock_are_added_with_the_default_namespace():
    assert graph_ros_args(['prog']) == ['prog', '--ros-args', '-r', '__ns:=/acme', '-r', '/clock:=/acme/clock']


def test_namespace_is_taken_from_the_command_line_and_callers_arguments_follow():
    args = graph_ros_args(['prog', '--ros-args', '-r', '__ns:=/cell_2', '--params-file', 'f.yaml', '-p', 'a:=1'])
    assert args == ['prog', '--ros-args', '-r', '__ns:=/cell_2', '-r', '/clock:=/cell_2/clock',
                    '-r', '__ns:=/cell_2', '--params-file', 'f.yaml', '-p', 'a:=1']


def test_explicit_namespace_wins_and_sim_time_is_left_to_the_caller():
    args = graph_ros_args([], 'x/')
    assert args == ['--ros-args', '-r', '__ns:=/x', '-r', '/clock:=/x/clock']
    assert not any('use_sim_time' in a for a in args)
