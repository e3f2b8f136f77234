"""Benchmark of the job recorder (issue 15): bytes per hole and the recorder's CPU.

The whole graph (sim bridge, kinematics, state publisher, avc, sequencer, each in its own process)
drills ``--holes`` holes of the sample grid at ``--speed`` x real time with a ``--drill-time`` s drill,
while its recorder (``acme-record --per-job``, as acme-cell starts it) runs in a process of its own. Figures: the bag's size per hole
(MCAP, zstd chunks) and per second of sim time, messages per hole, and the recorder's CPU (its
process's user + system time over the job's wall time, % of one core), against the bridge's.

Prints the figures, then one JSON line. ``python benchmarks/bench_recorder.py [--holes N] [--speed S]
[--drill-time S]``.
"""
import argparse
import json
import os
import sys
import tempfile
import time
import uuid
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _cpu_s(pid):
    """User + system CPU seconds of a process (from /proc)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--holes', type=int, default=10)
    parser.add_argument('--speed', type=float, default=5.0)
    parser.add_argument('--drill-time', type=float, default=5.0)
    args = parser.parse_args(argv)
    os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

    import rclpy

    from acme_sequencer.cell import GraphProcesses, wait_for_recorder
    from acme_sequencer.commander import AcmeCommander, TaskResult
    from acme_sequencer.poses import load_poses

    work = Path(tempfile.mkdtemp(prefix='bench-recorder-'))
    namespace = f'/bench_rec_{uuid.uuid4().hex[:6]}'
    graph = GraphProcesses(namespace, args.speed, str(work / 'journal'), log_dir=str(work),
                           record_dir=str(work / 'bags')).start()
    recorder = graph.processes['recorder']
    rclpy.init()
    acme = AcmeCommander(namespace, node_name='bench_recorder')
    try:
        assert acme.wait_until_active(60.0), 'graph did not come up'
        assert wait_for_recorder(acme.node, namespace, 60.0), 'the recorder did not come up'
        holes = load_poses(ROOT / 'samples' / 'grid_5x10.txt')[:args.holes]
        cpu0, bridge0, wall0 = _cpu_s(recorder.pid), _cpu_s(graph.processes['bridge'].pid), time.monotonic()
        assert acme.drill_holes(holes, f'bench-{uuid.uuid4().hex[:6]}', placement_confirmed=True,
                                drill_time_s=args.drill_time)
        result = acme.wait_until_complete()
        wall = time.monotonic() - wall0
        cpu, bridge_cpu = _cpu_s(recorder.pid) - cpu0, _cpu_s(graph.processes['bridge'].pid) - bridge0
        sim_s = acme.get_feedback().elapsed if acme.get_feedback() else float('nan')
        time.sleep(2.0)                               # the per-job bag closes a second after the job
    finally:
        acme.destroy()
        rclpy.try_shutdown()
        graph.stop()
    bags = sorted((work / 'bags').glob('*/metadata.yaml'))
    if result is not TaskResult.SUCCEEDED or not bags:
        print(f'job {result.name}, bags {bags}; recorder said:\n{(work / "recorder.log").read_text()}')
        return 1
    import yaml
    info = yaml.safe_load(bags[-1].read_text())['rosbag2_bagfile_information']
    size = sum(p.stat().st_size for p in bags[-1].parent.iterdir())
    figures = {
        'holes': args.holes, 'sim_real_time_factor': args.speed, 'drill_time_s': args.drill_time,
        'bag_bytes': size, 'bytes_per_hole': round(size / args.holes),
        'bytes_per_sim_s': round(size / sim_s) if sim_s == sim_s and sim_s > 0 else None,
        'messages': info['message_count'], 'messages_per_hole': round(info['message_count'] / args.holes),
        'recorder_cpu_percent': round(100.0 * cpu / wall, 1), 'bridge_cpu_percent': round(100.0 * bridge_cpu / wall, 1),
        'job_wall_s': round(wall, 1),
    }
    print(f'recorder: {args.holes} holes at sim x{args.speed:g} ({args.drill_time:g} s drilling), {wall:.1f} s wall')
    print(f'  bag {size / 1e6:.2f} MB: {figures["bytes_per_hole"] / 1e3:.1f} kB per hole, '
          f'{figures["messages_per_hole"]} messages per hole (MCAP, zstd chunks)')
    print(f'  recorder CPU {figures["recorder_cpu_percent"]} % of one core (bridge {figures["bridge_cpu_percent"]} %)')
    print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.exit(main())
