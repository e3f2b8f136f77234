"""Entry of the live loop process: ``python -m acme_avc.loop_process`` (started by LiveLoop, not by hand).

First it asks to die with its node (:func:`acme_avc.realtime.die_with_parent`). Before its
imports (numpy, scipy, python-control and the structural model: seconds of CPU) the process
raises its CPU share (nice -10, where allowed): on a loaded machine an ordinary process
took over a minute to start. It then runs :func:`acme_avc.live_loop.run_loop_process`, which
makes it real time.
"""
import argparse
import json
import os
import sys

__all__ = ['main']


def main(argv=None):
    """Parse the node's arguments, start the loop; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog='python -m acme_avc.loop_process',
        description="The avc node's real-time loop process (started by the node in mode: live, not by hand).",
        epilog='Exit status: 0 stopped (by the node or SIGTERM), 2 bad arguments or settings, 3 the loop failed.')
    parser.add_argument('--channel', required=True, help='name of the shared-memory block made by the node')
    parser.add_argument('--capacity', type=int, required=True, help='telemetry ring capacity, periods')
    parser.add_argument('--settings', required=True, help='flat settings as JSON (dotted names)')
    parser.add_argument('--parent', type=int, required=True, help='pid of the node: the loop dies with it')
    args = parser.parse_args(argv)
    from .realtime import die_with_parent
    if die_with_parent(args.parent) is False:
        return 0  # the node died while this process was starting: nothing to run for
    try:
        os.nice(-10)
    except OSError:
        pass  # not allowed: starts slower, runs the same
    from .live_loop import run_loop_process
    from .settings import AvcSettings
    try:
        return run_loop_process(args.channel, args.capacity, AvcSettings.from_flat(json.loads(args.settings)))
    except (ValueError, FileNotFoundError) as error:
        print(f'avc loop: {error}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
