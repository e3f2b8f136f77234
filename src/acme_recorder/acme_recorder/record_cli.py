"""`acme-record`: record the ACME graph to rosbag2/MCAP directories, on demand or one per job.

    acme-record                               # one bag now, until Ctrl-C: runs/recordings/<time>/
    acme-record --duration 60 -o runs/cell    # one bag of 60 s (wall) in runs/cell/<time>/
    acme-record --per-job                     # one bag per drilling job, <job_id>-<time>/, until Ctrl-C

Records the robot description, joint and motor states, clamp force (and its wrench), vacuum, tool
state, TCP pose, machine state, /tf and /tf_static, the cell handshake, AVC telemetry, /diagnostics,
/rosout, the drill_sequence action's feedback and status, and the job's journal records
(``<ns>/journal``). ``acme-cell`` and ``acme-ur-cell`` start it (``--per-job``) with their graph. On a ROS install ``ros2 bag info DIR`` and
``ros2 bag play DIR`` read the result (MCAP storage plugin); Foxglove opens the .mcap file.
(``ros2 run acme_recorder record`` on a ROS install.)
"""
import signal
import sys
import threading
import time

from acme_common.cli import exits_quietly_on_closed_pipe, program_parser

__all__ = ['main']
EXIT_CODES = {0: 'recorded and closed (also after Ctrl-C or SIGTERM)', 2: 'bad arguments or parameters'}


def _parse_args(argv):
    summary, _, epilog = __doc__.partition('\n\n')
    parser = program_parser('acme-record', 'acme_recorder', summary, EXIT_CODES, epilog)
    parser.add_argument('-o', '--output-dir', default='runs/recordings', help='where bags go (default runs/recordings)')
    parser.add_argument('--per-job', action='store_true', help='one bag per drilling job instead of one now')
    parser.add_argument('--name', default='', help='bag directory name (default: the start time)')
    parser.add_argument('--duration', type=float, help='stop after this many wall seconds (default: Ctrl-C)')
    parser.add_argument('--journal-dir', default='', help="the sequencer's journal directory "
                        '(default $ACME_JOURNAL_DIR or ~/.local/state/acme/journal)')
    parser.add_argument('--namespace', default='/acme', help='the ACME graph namespace (default /acme)')
    parser.add_argument('--use-sim-time', action='store_true', help='stamp with the graph clock <ns>/clock (sim)')
    return parser.parse_args(argv)


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-record``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    if args.duration is not None and not args.duration > 0:
        print('acme-record: --duration must be > 0', file=sys.stderr)
        return 2
    import rclpy
    from rclpy.executors import MultiThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.signals import SignalHandlerOptions

    from acme_common.graph import graph_ros_args

    from .recorder_node import Recorder

    # SIGTERM (also the parent-death signal under acme-cell) closes the bag as Ctrl-C does; rclpy's own
    # handlers would only shut its context down and leave this loop running.
    rclpy.init(args=graph_ros_args([], args.namespace), signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    overrides = [Parameter('output_dir', value=args.output_dir), Parameter('per_job', value=args.per_job),
                 Parameter('journal_dir', value=args.journal_dir), Parameter('bag_name', value=args.name),
                 Parameter('use_sim_time', value=args.use_sim_time)]
    try:
        recorder = Recorder(parameter_overrides=overrides)
    except (ValueError, FileExistsError) as error:
        print(f'acme-record: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(recorder)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        deadline = None if args.duration is None else time.monotonic() + args.duration
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.1)
    except KeyboardInterrupt:
        pass
    finally:
        bags = recorder.stop()
        executor.shutdown(timeout_sec=2.0)
        spinner.join(2.0)       # a spin thread still in rcl at exit aborted the interpreter ('terminate called')
        recorder.destroy_node()
        rclpy.try_shutdown()
    for bag in bags:
        print(f'acme-record: wrote {bag}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
