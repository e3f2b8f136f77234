"""Benchmark of the drilling sequence in simulation (issue 4).

1. Cycle time per hole on the shipped 5 x 10 sample grid with the thesis' actuator speeds and a 5 s
   drill time, with its phase breakdown from the action feedback (sim time), against the thesis'
   12 s per hole and the planner's estimate. Bridge and kinematics run in their own processes, the
   sequencer in this one, so its software overhead per hole (wall time not spent waiting for the
   plant) is measured too. The sim runs at ``--speed`` x real time; each wall-clock latency of the
   graph costs ``speed`` times as much sim time, so keep it low for a faithful cycle time.
2. Memory of a 1000-hole job (``--big-holes``; ``make bench`` runs 150) at a high sim speed (``--max-speed``, default x20: the fastest at which
   the bridge still tracks its moves on this 2-core host; every node in its own process, publish
   rates lowered): the sequencer's resident memory sampled along the job must stay flat. Drill time
   0.2 s there: the figure is about memory, not cycle time.

3. Planning at scale, each size in a process of its own: a 1,000- and a 10,000-hole program (a
   jittered 2 mm grid) through the one validation (IPK, spacing, caps) and the planner (order and
   estimate): plan time, the process's peak RSS (and its growth over the imports), and the cost of
   one action-feedback message in the middle of the job (must not grow with N).

Prints the figures, then one JSON line. ``python benchmarks/bench_sequencer.py [--holes N] [--speed S] [--load-cell-hz 10|80]
[--big-holes N (0: skip)] [--max-speed S] [--plan-sizes 1000,10000]``.
"""
import argparse
import json
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
THESIS_CYCLE_S = 12.0
TARGET_CYCLE_S = 7.0     # issue 10: at 80 Hz, with the approach speed the bounded press allows


def _rss_kib(pid):
    with open(f'/proc/{pid}/status') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError(f'no VmRSS for pid {pid}')


def cycle_time(context, holes, speed, journal_dir, load_cell_hz):
    """Drill ``holes`` with the in-process sequencer; returns the figures."""
    from rclpy.executors import MultiThreadedExecutor
    from rclpy.parameter import Parameter

    from acme_sequencer.cell import GraphProcesses
    from acme_sequencer.drill_client import DrillClient
    from acme_sequencer.report import mean_hole_cycle_s, phase_breakdown
    from acme_common.graph import graph_ros_args
    from acme_sequencer.sequencer_node import SequencerNode

    namespace = '/acme_bench'
    graph = GraphProcesses(namespace, speed, log_dir=tempfile.mkdtemp(prefix='bench-seq-'))
    graph._spawn('bridge', 'acme_hw_bridge.bridge_node', 'bridge.yaml',
                 {'autostart': 'true', 'sim.real_time_factor': repr(float(speed)),
                  'sim.load_cell_rate_hz': repr(float(load_cell_hz))})
    graph._spawn('kinematics', 'acme_kinematics.kinematics_node', 'kinematics.yaml', {})
    sequencer = SequencerNode(cli_args=graph_ros_args([], namespace) + ['-p', 'use_sim_time:=true'], use_global_arguments=False, context=context,
                              parameter_overrides=[Parameter('journal_dir', value=str(journal_dir))])
    executor = MultiThreadedExecutor(num_threads=4, context=context)
    executor.add_node(sequencer)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    client = DrillClient(namespace, context=context)
    try:
        if not client.wait_for_sequencer(30.0):
            raise RuntimeError('sequencer not up')
        run = client.drill(holes, f'bench-{int(time.time())}', placement_confirmed=True, drill_time_s=5.0)
    finally:
        client.close()
        executor.shutdown(timeout_sec=2.0)
        sequencer.destroy_node()
        graph.stop()
    if run.result is None or run.result.drilled != len(holes):
        raise RuntimeError(f'the benchmark job did not drill every hole: {run.result and run.result.message}')
    breakdown = phase_breakdown(run.events)
    cycle, means = mean_hole_cycle_s(breakdown)
    # The first hole also lowers Z from home (76 mm) to the panel: report the steady holes too.
    steady = {phase: float(np.mean(times[1:])) if len(times) > 1 else float(times[0])
              for phase, times in breakdown.items() if phase in means}
    stats = sequencer.last_job_stats
    return {'cycle': cycle, 'means': means, 'steady': steady, 'wall_s': stats['wall_s'],
            'overhead_per_hole_s': stats['overhead_wall_s'] / len(holes), 'drilled': run.result.drilled}


def memory(context, hole_count, journal_dir, speed):
    """RSS of a sequencer process along a ``hole_count``-hole job at maximum sim speed."""
    from acme_sequencer.cell import GraphProcesses
    from acme_sequencer.drill_client import DrillClient
    from acme_sequencer.poses import HolePose

    # A grid over the workspace (spacing above min_hole_spacing_m: 5.4 mm for 1,000 holes), shuffled so
    # that the planner has to order it.
    columns = int(np.ceil(np.sqrt(hole_count * 0.19 / 0.15)))
    rows = -(-hole_count // columns)
    index = np.random.default_rng(7).permutation(hole_count)
    xs = 0.20 + 0.19 * (index % columns) / max(columns - 1, 1)
    ys = 0.21 + 0.15 * (index // columns) / max(rows - 1, 1)
    holes = [HolePose(f'M{i:04d}', (float(x), float(y), -0.02775), 0.0, 0.0) for i, (x, y) in enumerate(zip(xs, ys))]
    namespace = '/acme_bench_mem'
    # Lower publish rates (in sim time) so that the host's CPU goes into simulated time, not messages.
    # The load cell keeps its 80 Hz: at 10 Hz a 16-sample noise window spans whole 0.2 s holes, and
    # their press and release steps read as a noisy load cell.
    graph = GraphProcesses(namespace, speed, str(journal_dir), log_dir=tempfile.mkdtemp(prefix='bench-mem-'),
                           extra_bridge_params={'joint_state_rate_hz': '25.0', 'status_rate_hz': '10.0'}).start()
    client = DrillClient(namespace, context=context)
    samples = []
    started = time.monotonic()
    try:
        if not client.wait_for_sequencer(30.0):
            raise RuntimeError('sequencer not up')
        pid = graph.processes['sequencer'].pid
        seen = set()

        def on_feedback(feedback):
            done = feedback.last_result.id
            if done and done not in seen:
                seen.add(done)
                if len(seen) % max(hole_count // 20, 1) == 0:
                    samples.append((len(seen), _rss_kib(pid)))
        client.on_feedback = on_feedback
        run = client.drill(holes, f'bench-mem-{int(time.time())}', placement_confirmed=True, drill_time_s=0.2)
    finally:
        client.close()
        graph.stop()
    wall = time.monotonic() - started
    if len(samples) < 2:
        raise RuntimeError(f'the memory job stopped after {len(seen)} holes: {run.result and run.result.message}')
    counts, rss = np.array(samples, dtype=float).T
    half = len(counts) // 2
    slope = np.polyfit(counts[half:], rss[half:], 1)[0] if half >= 2 else float('nan')
    return {'samples': samples, 'slope_kib_per_hole': float(slope), 'wall_s': wall,
            'drilled': run.result.drilled if run.result else 0,
            'message': run.result.message if run.result else 'no result',
            'rss_first_kib': int(rss[0]), 'rss_last_kib': int(rss[-1])}


def _peak_rss_mib():
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def plan_figures(count):
    """Validate and plan a ``count``-hole program in this process; feedback cost mid-job. Returns the figures."""
    os.environ.setdefault('ACME_CONFIG_DIR', str(ROOT / 'config'))
    from dataclasses import replace

    from acme_msgs.action import DrillSequence
    from acme_sequencer.poses import HolePose
    from acme_sequencer.sequence import Event, TaskSequence
    from acme_sequencer.sequencer_node import feedback_for
    from acme_sequencer.settings import load_settings
    from acme_sequencer.validation import JobRequest, MachineLimits, validate_job

    settings = replace(load_settings(ROOT / 'config' / 'sequencer.yaml'), min_hole_spacing_m=0.0015)
    limits = MachineLimits.from_config()
    columns = 125
    rng = np.random.default_rng(11)
    index = np.arange(count)
    x = 0.170 + 0.002 * (index % columns) + rng.uniform(-2e-4, 2e-4, count)
    y = 0.200 + 0.002 * (index // columns) + rng.uniform(-2e-4, 2e-4, count)
    holes = [HolePose(f'H{i:05d}', (float(x[i]), float(y[i]), -0.02775), 0.0, 0.0, f'bench.txt:{i + 1}')
             for i in range(count)]
    import scipy.spatial  # noqa: F401  (a one-time import, not planning: the node has it after its first goal)
    baseline = _peak_rss_mib()
    started, started_cpu = time.perf_counter(), time.process_time()
    job = validate_job(holes, JobRequest(allow_large=True), settings, limits)
    plan_s, plan_cpu_s = time.perf_counter() - started, time.process_time() - started_cpu
    peak = _peak_rss_mib()
    plan = job.plan
    sequence = TaskSequence(plan.holes, plan.order, plan.preset, None, True)
    t_s, phase = 0.0, sequence.start(0.0)
    while sequence.done_count < count // 2:
        t_s += 1.0
        phase = sequence.handle(Event.PHASE_DONE, t_s)
    calls = 2000
    started = time.perf_counter()
    for _ in range(calls):
        feedback = feedback_for(DrillSequence.Feedback(), sequence, plan.estimate, 812.0, t_s)
    feedback_us = (time.perf_counter() - started) / calls * 1e6
    assert feedback.last_result.id and phase.value == feedback.phase
    return {'holes': count, 'plan_s': plan_s, 'plan_cpu_s': plan_cpu_s, 'load_average': os.getloadavg()[0],
            'peak_rss_mib': peak, 'rss_growth_mib': peak - baseline,
            'feedback_us': feedback_us, 'estimated_total_h': plan.estimate.total_s / 3600.0}


def plan_at_scale(sizes):
    """:func:`plan_figures` for each size, each in a fresh interpreter (a clean peak RSS)."""
    import subprocess

    from acme_common.processes import dies_with_parent
    results = []
    for count in sizes:
        done = subprocess.run([sys.executable, __file__, '--plan-only', str(count)], capture_output=True, text=True,
                              timeout=600, check=True, preexec_fn=dies_with_parent())
        results.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--holes', type=int, default=20, help='holes of the sample grid for the cycle time (<= 50)')
    parser.add_argument('--speed', type=float, default=2.0, help='sim real-time factor for the cycle time')
    parser.add_argument('--load-cell-hz', type=float, default=80.0, choices=(10.0, 80.0),
                        help='HX711 rate of the cycle-time run: the bounded press slows to what it allows')
    parser.add_argument('--big-holes', type=int, default=1000, help='holes of the memory run (default 1000)')
    parser.add_argument('--max-speed', type=float, default=20.0,
                        help='sim factor of the memory run (the fastest the bridge tracks moves at on 2 cores)')
    parser.add_argument('--plan-sizes', default='1000,10000', help='program sizes of the planning figures ("": skip)')
    parser.add_argument('--plan-only', type=int, help=argparse.SUPPRESS)   # one size, in this process (JSON)
    args = parser.parse_args(argv)
    if args.plan_only:
        print(json.dumps(plan_figures(args.plan_only)))
        return 0
    scale = plan_at_scale([int(n) for n in args.plan_sizes.split(',') if n.strip()])
    for row in scale:
        print(f'planning {row["holes"]:>6} holes: validate + order + estimate {row["plan_s"]:.2f} s wall '
              f'({row["plan_cpu_s"]:.2f} s CPU, host load average {row["load_average"]:.1f}), peak RSS '
              f'{row["peak_rss_mib"]:.0f} MiB (+{row["rss_growth_mib"]:.0f} MiB over the imports), one feedback '
              f'message mid-job {row["feedback_us"]:.0f} us', flush=True)

    from acme_common.domain import isolate_ros_domain
    isolate_ros_domain()
    os.environ.setdefault('ACME_CONFIG_DIR', str(ROOT / 'config'))
    import rclpy

    from acme_kinematics import HOME_Q
    from acme_kinematics import ipk
    from acme_sequencer.planning import estimate_cycle, order_holes
    from acme_sequencer.poses import load_poses
    from acme_sequencer.settings import load_settings

    holes = load_poses(ROOT / 'samples' / 'grid_5x10.txt')[:args.holes]
    settings = load_settings(ROOT / 'config' / 'sequencer.yaml')
    q = ipk(np.array([h.transform() for h in holes]))
    estimate = estimate_cycle(q, order_holes(q, HOME_Q, settings.speeds), HOME_Q, settings.speeds,
                              settings.cycle_params())

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        with tempfile.TemporaryDirectory() as journal_dir:
            cycle = cycle_time(context, holes, args.speed, Path(journal_dir) / 'cycle', args.load_cell_hz)
            steady = sum(cycle['steady'].values())
            print(f'cycle time on {len(holes)} holes of the 5 x 10 sample grid (sim x{args.speed:g}, 5 s drilling, '
                  f'thesis speeds, load cell {args.load_cell_hz:g} Hz):')
            print(f'  {cycle["cycle"]:.2f} s per hole (thesis {THESIS_CYCLE_S:.0f} s, '
                  f'target <= {TARGET_CYCLE_S:.0f} s, planner estimate {estimate.per_hole_s.mean():.2f} s)')
            for phase, seconds in cycle['means'].items():
                print(f'    {phase.value:<12} {seconds:5.2f} s   (after the first hole '
                      f'{cycle["steady"][phase]:5.2f} s; estimate {estimate.mean_by_phase_s()[phase]:5.2f} s)')
            positioning_clamping = sum(list(cycle['steady'].values())[:2])
            print(f'  after the first hole: {steady:.2f} s per hole, of which positioning + clamping '
                  f'{positioning_clamping:.2f} s (thesis ~7 s)')
            print(f'  sequencer software overhead {cycle["overhead_per_hole_s"] * 1e3:.1f} ms wall per hole '
                  f'(job wall time {cycle["wall_s"]:.1f} s)', flush=True)
            mem = memory(context, args.big_holes, Path(journal_dir) / 'memory', args.max_speed) \
                if args.big_holes else None
    finally:
        context.try_shutdown()
    if mem is not None:
        print(f'memory of a {args.big_holes}-hole job at sim x{args.max_speed:g} ({mem["wall_s"]:.0f} s wall, '
              f'{mem["drilled"]} drilled): sequencer RSS {mem["rss_first_kib"] / 1024:.1f} MiB after '
              f'{mem["samples"][0][0]} holes -> {mem["rss_last_kib"] / 1024:.1f} MiB after {mem["samples"][-1][0]}; '
              f'slope over the second half {mem["slope_kib_per_hole"]:.2f} KiB per hole')
        if mem['drilled'] < args.big_holes:
            print(f'memory job ended early: {mem["message"]}')
    figures = {
        'cycle_time_per_hole_s': round(cycle['cycle'], 3),
        'cycle_time_steady_per_hole_s': round(steady, 3),
        **{f'phase_{phase.value}_s': round(seconds, 3) for phase, seconds in cycle['means'].items()},
        'thesis_cycle_time_per_hole_s': THESIS_CYCLE_S,
        'estimated_cycle_time_per_hole_s': round(float(estimate.per_hole_s.mean()), 3),
        'sim_real_time_factor': args.speed,
        'load_cell_rate_hz': args.load_cell_hz,
        'software_overhead_per_hole_ms': round(cycle['overhead_per_hole_s'] * 1e3, 2),
    }
    for row in scale:
        figures.update({f'plan_{row["holes"]}_s': round(row['plan_s'], 3),
                        f'plan_{row["holes"]}_cpu_s': round(row['plan_cpu_s'], 3),
                        f'plan_{row["holes"]}_peak_rss_mib': round(row['peak_rss_mib'], 1),
                        f'plan_{row["holes"]}_rss_growth_mib': round(row['rss_growth_mib'], 1),
                        f'feedback_{row["holes"]}_us': round(row['feedback_us'], 1)})
    if mem is not None:
        figures.update({'memory_job_holes': args.big_holes, 'memory_sim_real_time_factor': args.max_speed,
                        'memory_rss_start_mib': round(mem['rss_first_kib'] / 1024, 2),
                        'memory_rss_end_mib': round(mem['rss_last_kib'] / 1024, 2),
                        'memory_drilled_holes': mem['drilled'],
                        # null, not NaN (not JSON), when too few samples were taken for a slope.
                        'memory_slope_kib_per_hole': (round(mem['slope_kib_per_hole'], 3)
                                                      if np.isfinite(mem['slope_kib_per_hole']) else None)})
    print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.exit(main())
