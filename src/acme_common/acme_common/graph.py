"""Start a node of an ACME graph the same way in every entry script (no launch files needed).

Every node of a graph runs in the graph's namespace (default ``/acme``) with ``/clock`` remapped to
``<ns>/clock``, so that two ACME graphs in one ROS domain never share a simulated clock. Sim time
itself is a choice of whoever starts the graph (``-p use_sim_time:=true`` with the sim bridge, as
``acme-cell`` does); on the real machine every node runs on the system clock, ROS' default.
"""
import os
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.signals import SignalHandlerOptions, install_signal_handlers
from rclpy.utilities import remove_ros_args

from .cli import program_parser

__all__ = ['DEFAULT_NAMESPACE', 'graph_ros_args', 'run_node']

DEFAULT_NAMESPACE = '/acme'

NODE_EXIT_CODES = {0: 'shut down (Ctrl-C, SIGTERM or a shutdown request)',
                   2: 'a parameter was refused (the message names it)'}
_ROS_ARGUMENTS_HELP = f"""ROS arguments (after --ros-args):
  -r __ns:=/acme2              graph namespace (default {DEFAULT_NAMESPACE}; the clock is remapped into it)
  --params-file config/F.yaml  parameters (one file per concern under config/)
  -p name:=value               one parameter, e.g. -p use_sim_time:=true beside the sim bridge"""


def graph_ros_args(args, namespace=None):
    """``args`` plus the graph's remaps: ``__ns:=<ns>`` and ``/clock:=<ns>/clock``.

    The namespace is ``namespace`` if given, else the ``__ns:=`` already in ``args``, else
    ``/acme``. The remaps go first after ``--ros-args``, so that the caller's own ones win.
    """
    args = list(args or [])
    if namespace is None:
        namespace = next((a.split(':=', 1)[1] for a in args if a.startswith('__ns:=')), DEFAULT_NAMESPACE)
    namespace = '/' + namespace.strip('/')
    remaps = ['-r', f'__ns:={namespace}', '-r', f'/clock:={namespace}/clock']
    if '--ros-args' not in args:
        return args + ['--ros-args'] + remaps
    position = args.index('--ros-args') + 1
    return args[:position] + remaps + args[position:]


def run_node(make_node, args=None, num_threads=2, on_start=None, on_exit=None):
    """Init rclpy with the graph's arguments, build the node, spin it until Ctrl-C or shutdown.

    Parameters
    ----------
    make_node : callable
        Builds the node; a ValueError (a refused parameter) ends the program with status 2.
    args : list of str, optional
        Command line (default ``sys.argv``).
    on_start, on_exit : callable(node), optional
        Run before spinning (e.g. lifecycle autostart) and before the node is destroyed (e.g. a safe stop).

    Returns
    -------
    int
        Exit status.
    """
    argv = sys.argv if args is None else args
    _answer_help_and_version(make_node, argv)
    # rclpy's handlers only wake an executor: a SIGTERM while the node builds (seconds for the AVC's
    # models on a busy machine; nothing is driven yet) would wait for the build. Python's defaults end it
    # at once (SIGTERM) or raise KeyboardInterrupt (Ctrl-C); rclpy's take over once there is a node to spin.
    rclpy.init(args=graph_ros_args(argv), signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = make_node()
    except ValueError as error:
        print(f'{getattr(make_node, "__name__", "node")}: refused: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:
        rclpy.try_shutdown()
        return 0
    install_signal_handlers(SignalHandlerOptions.ALL)
    executor = MultiThreadedExecutor(num_threads=num_threads)
    executor.add_node(node)
    try:
        if on_start is not None:
            on_start(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if on_exit is not None:
            on_exit(node)
        executor.shutdown(timeout_sec=5.0)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _answer_help_and_version(make_node, argv):
    """``--help`` and ``--version`` of a node's program, answered before ROS starts (they exit)."""
    module = sys.modules.get(getattr(make_node, '__module__', ''), None)
    package = module.__name__.split('.')[0] if module else 'acme_common'
    description = ((module.__doc__ or '') if module else '').strip().split('\n\n')[0]
    parser = program_parser(os.path.basename(argv[0]) if argv else package, package, description,
                            NODE_EXIT_CODES, epilog=_ROS_ARGUMENTS_HELP)
    parser.parse_known_args(remove_ros_args(argv)[1:])
