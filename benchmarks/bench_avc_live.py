"""Benchmark of the live AVC loop process (issue 13): its timing at 5 and 10 kHz, alone and under load.

Four runs of ``--run-s`` (default 60 s) each: 5 kHz and 10 kHz, first with nothing of ours in the
background, then with the demo cell (``acme-cell``: bridge, kinematics and sequencer processes
drilling the sample grid, restarted when it finishes) running alongside in a ROS domain of its own.
Each run starts the loop process exactly as the ``avc`` node does (:class:`LiveLoop`, settings from
config/avc.yaml with the rate and the 45 N sine load case), engages it, lets it settle for 2 s,
then reads its telemetry ring every 20 ms as the node does and judges every period:

- achieved rate: periods / wall time between the first and the last period start;
- overruns: periods whose work ended after the next deadline (their missed deadlines dropped);
- jitter: |period start - previous period start - nominal period|, p50 / p99 / max;
- lateness: period start - its deadline (how late the sleep + spin woke), p99 / max;
- work: time of one period's step (sensors, controller, supervisor, simulated damper), p50 / p99 / max,
  and the part of it in the controller and the supervisor (the compiled step's, ``--step``);
- worst preemption: the longest gap between two clock reads while spinning to a deadline, the
  loop being off its core (another task, an interrupt, the hypervisor descheduling the vCPU);
- periods longer than 5 and than ``live.stall_periods`` periods (what a watchdog at that limit
  would call a stall), the watchdog's faults (the loop is then restarted, as ``avc/enable`` does),
  the supervisor's trip if any, and the nose RMS over the uncontrolled RMS (the damper working).

First, per rate, the machine's floor: a loop process set up the same way (pinned, SCHED_FIFO,
memory locked, cores kept awake) whose period does no work at all, paced by the same sleep and
spin. What it misses, the machine misses: no step, however fast, does better.

Prints the machine (cores, kernel, PREEMPT_RT, isolated cores, RT throttling, load average), one
line per run, then ONE JSON line. Others share this machine: the load average printed with each
run says how alone "alone" was.

    .venv/bin/python benchmarks/bench_avc_live.py [--run-s 60] [--rates 5000 10000] [--no-load] [--step python]
"""
import argparse
import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile
import time

import numpy as np

from acme_avc.live_loop import OVERRAN, LiveLoop
from acme_avc.loop import ControlLoop
from acme_avc.realtime import die_with_parent, make_realtime, system_facts
from acme_avc.settings import load_settings
from acme_common.domain import isolate_ros_domain
from acme_common.processes import start_child

ROOT = Path(__file__).resolve().parents[1]


class DemoCell:
    """The demo cell drilling in the background, restarted whenever it finishes (a context manager)."""

    def __init__(self, directory):
        self._directory = directory
        self._process = None
        self.runs = 0

    def _start(self):
        self.runs += 1
        self._log = open(os.path.join(self._directory, f'cell-{self.runs}.log'), 'w')
        self._process = start_child(
            [sys.executable, '-m', 'acme_sequencer.cell', '--no-progress', '--report-dir', self._directory,
             '--log-dir', self._directory], stdout=self._log, stderr=subprocess.STDOUT, cwd=ROOT)

    def keep_running(self):
        """Restart the cell if its job ended."""
        if self._process.poll() is not None:
            self._log.close()
            self._start()

    def __enter__(self):
        self._start()
        return self

    def __exit__(self, *exc):
        self._process.terminate()  # the cell cancels its job safely and stops its graph on SIGTERM/SIGINT
        try:
            self._process.wait(timeout=20.0)
        except subprocess.TimeoutExpired:
            self._process.kill()
            self._process.wait()
        self._log.close()


def other_realtime_tasks():
    """User-space SCHED_FIFO / SCHED_RR processes not started by this benchmark, as 'name (pid)' strings.

    Another engineer's live loop on the same core halves what this one gets: a run that had one
    beside it says so in its figures instead of passing for this machine's.
    """
    found = []
    for entry in os.scandir('/proc'):
        if not entry.name.isdigit():
            continue
        try:
            with open(f'/proc/{entry.name}/stat') as stream:
                head, tail = stream.read().rsplit(')', 1)
            with open(f'/proc/{entry.name}/cmdline', 'rb') as stream:
                user_space = bool(stream.read(1))  # kernel threads have no command line
        except OSError:
            continue
        fields = tail.split()
        ours = int(fields[1]) == os.getpid()  # the loop and floor processes
        if user_space and not ours and int(fields[38]) in (os.SCHED_FIFO, os.SCHED_RR):
            found.append(f'{head.split("(", 1)[1]} ({entry.name})')
    return found


class _NoWork(ControlLoop):
    """run_live's pacing with an empty period."""

    def step(self, overran=False):
        pass


def floor_child(rate_hz, run_s, parent_pid):
    """Body of the floor process: the loop's real-time set-up and pacing, no work; prints its figures (JSON)."""
    if die_with_parent(parent_pid) is False:
        return
    values = load_settings(ROOT / 'config' / 'avc.yaml', {'mode': 'live', 'rate_hz': rate_hz}).values
    report = make_realtime(None if values['live.cpu'] < 0 else values['live.cpu'], values['live.priority'],
                           values['live.wake_latency_us'])
    loop = _NoWork(None, None, None, 1.0 / rate_hz)
    starts = np.zeros(int(rate_hz * run_s), dtype=np.int64)

    def on_period(start_ns, late_ns, work_ns, gap_ns, overran):
        starts[loop.steps] = start_ns
        loop.steps += 1

    timing = loop.run_live(_Never(), max_periods=len(starts), spin_s=values['live.spin_fraction'] / rate_hz,
                           on_period=on_period)
    jitter = np.abs(np.diff(starts) * 1e-9 - 1.0 / rate_hz)
    print(json.dumps({'rate_hz': round(timing.rate_hz, 1), 'periods': len(starts), 'overruns': timing.overruns,
                      'overrun_fraction': timing.overruns / len(starts),
                      'jitter_p50_us': round(1e6 * np.percentile(jitter, 50), 2),
                      'jitter_p99_us': round(1e6 * np.percentile(jitter, 99), 2),
                      'jitter_max_us': round(1e6 * jitter.max(), 1), 'realtime': report.summary()}))


class _Never:
    def is_set(self):
        return False


def floor(rate_hz, run_s):
    """The machine's floor at a rate (see the module docstring): its figures (dict)."""
    child = start_child([sys.executable, __file__, '--floor-child', str(rate_hz), str(run_s), str(os.getpid())],
                        stdout=subprocess.PIPE, text=True)
    others = set()
    while child.poll() is None:
        others.update(other_realtime_tasks())
        time.sleep(1.0)
    out = child.stdout.read()
    if child.returncode:
        raise RuntimeError(f'the floor process failed (exit {child.returncode})')
    return {**json.loads(out.strip().splitlines()[-1]), 'other_realtime_tasks': sorted(others)}


def run(settings, run_s, background=None):
    """One timed run of the loop process; returns its figures (dict).

    A fault latched by the watchdog (the node would disable the amplifier) is counted, and the loop
    restarted as ``avc/enable`` would, so the run still spans ``run_s``; periods are judged within
    each process's life.
    """
    loop = LiveLoop(settings)
    segments, faults = [[]], []
    try:
        report = loop.wait_running()
        loop.set_engaged(True)
        time.sleep(2.0)
        loop.take()
        end = time.monotonic() + run_s
        load = os.getloadavg()[0]
        others = set()
        while time.monotonic() < end:
            time.sleep(0.02)
            if len(segments[-1]) % 50 == 0:  # once a second
                others.update(other_realtime_tasks())
            segments[-1].append(loop.take())
            if loop.fault:
                faults.append(loop.fault)
                restarting = time.monotonic()
                loop.restart()
                loop.wait_running()
                end += time.monotonic() - restarting  # the run judges periods, not the restart (minutes when loaded)
                segments.append([])
            if background is not None:
                background.keep_running()
        supervisor = loop.snapshot().supervisor
    finally:
        loop.close()
    parts = [np.concatenate(chunks) for chunks in segments if chunks]
    records = np.concatenate(parts)
    if len(records) < 2:
        raise RuntimeError(f'the loop process gave {len(records)} periods; faults: {faults or "none"}')
    period_s = settings.dt_s
    periods = np.concatenate([np.diff(part['start_ns']) * 1e-9 for part in parts])
    span_s = sum((part['start_ns'][-1] - part['start_ns'][0]) * 1e-9 for part in parts if len(part) > 1)
    jitter = np.abs(periods - period_s)
    late, work, gap = records['late_ns'] * 1e-9, records['work_ns'] * 1e-9, records['gap_ns'] * 1e-9
    control = records['control_ns'] * 1e-9
    overruns = int(np.count_nonzero(records['flags'] & OVERRAN))
    accel, uncontrolled = records['accel'], records['accel_uncontrolled']
    stall_periods = settings.values['live.stall_periods']
    return {'rate_hz': round(len(periods) / span_s, 1), 'periods': len(records),
            'overruns': overruns, 'overrun_fraction': overruns / len(records),
            'jitter_p50_us': round(1e6 * np.percentile(jitter, 50), 2), 'jitter_p99_us': round(1e6 * np.percentile(jitter, 99), 2),
            'jitter_max_us': round(1e6 * jitter.max(), 1), 'late_p99_us': round(1e6 * np.percentile(late, 99), 2),
            'late_max_us': round(1e6 * late.max(), 1), 'work_p50_us': round(1e6 * np.percentile(work, 50), 2),
            'work_p99_us': round(1e6 * np.percentile(work, 99), 2), 'work_max_us': round(1e6 * work.max(), 1),
            'control_p50_us': round(1e6 * np.percentile(control, 50), 2),
            'control_p99_us': round(1e6 * np.percentile(control, 99), 2), 'control_max_us': round(1e6 * control.max(), 1),
            'worst_preemption_us': round(1e6 * gap.max(), 1),
            'preemptions_over_20us': int(np.count_nonzero(gap > 20e-6)),
            'gaps_over_5_periods': int(np.count_nonzero(periods > 5 * period_s)),
            f'gaps_over_{stall_periods}_periods': int(np.count_nonzero(periods > stall_periods * period_s)),
            'watchdog_faults': faults, 'lost_records': loop.lost, 'supervisor': supervisor,
            'accel_rms_ratio': round(float(np.sqrt(np.mean(accel ** 2) / np.mean(uncontrolled ** 2))), 3),
            'load_average_1min': round(load, 2), 'realtime': report, 'other_realtime_tasks': sorted(others)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--run-s', type=float, default=60.0, help='length of each run, s (default 60)')
    parser.add_argument('--rates', type=float, nargs='+', default=[5000.0, 10000.0], help='loop rates, Hz')
    parser.add_argument('--no-load', action='store_true', help='skip the runs under the demo cell')
    parser.add_argument('--step', choices=('auto', 'compiled', 'python'), default=None,
                        help="the loop's step (default: config/avc.yaml's, auto: compiled when built)")
    parser.add_argument('--floor-child', nargs=3, type=float, metavar=('RATE_HZ', 'RUN_S', 'PARENT_PID'),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.floor_child:
        rate_hz, run_s, parent_pid = args.floor_child
        floor_child(rate_hz, run_s, int(parent_pid))
        return
    isolate_ros_domain()
    facts = system_facts()
    print(f'machine: {facts["cpus"]} cores, kernel {facts["kernel"]}, PREEMPT_RT {"yes" if facts["preempt_rt"] else "no"}, '
          f'isolated cores: {facts["isolated_cpus"] or "none"}, RT throttling {facts["rt_runtime_us"]} us/s, '
          f'load average {os.getloadavg()[0]:.1f} (others share this machine)')
    base = load_settings(ROOT / 'config' / 'avc.yaml')
    figures = {'cpu_count': facts['cpus'], 'preempt_rt': facts['preempt_rt'], 'isolated_cpus': facts['isolated_cpus'],
               'rt_runtime_us': facts['rt_runtime_us'], 'run_s': args.run_s}
    for rate in args.rates:
        key = f'{int(rate / 1000)}khz_floor'
        figures[key] = result = floor(rate, args.run_s)
        print(f'{rate / 1000:.0f} kHz floor     ({args.run_s:.0f} s, a period doing nothing): achieved {result["rate_hz"]:.1f} Hz, '
              f'overruns {result["overruns"]} of {result["periods"]} ({100 * result["overrun_fraction"]:.3f} %), '
              f'jitter p50 {result["jitter_p50_us"]:.1f} / p99 {result["jitter_p99_us"]:.1f} / max '
              f'{result["jitter_max_us"]:.0f} us' + (f'; NOT ALONE: other real-time tasks ran: '
                                                       f'{", ".join(result["other_realtime_tasks"])}'
                                                       if result['other_realtime_tasks'] else ''))
    conditions = [('alone', False)] + ([] if args.no_load else [('demo_cell', True)])
    with tempfile.TemporaryDirectory(prefix='bench-avc-live-') as directory:
        for condition, loaded in conditions:
            for rate in args.rates:
                # A start takes minutes on a machine this loaded: the run judges periods, not start-up.
                settings = load_settings(ROOT / 'config' / 'avc.yaml', {
                    'mode': 'live', 'rate_hz': rate, 'sim_load_case': 'sine', 'live.start_timeout_s': 300.0,
                    **({} if args.step is None else {'step': args.step})})
                if loaded:
                    with DemoCell(directory) as cell:
                        time.sleep(5.0)  # the graph up and drilling
                        result = run(settings, args.run_s, cell)
                    result['cell_runs'] = cell.runs
                else:
                    result = run(settings, args.run_s)
                key = f'{int(rate / 1000)}khz_{condition}'
                stall = settings.values['live.stall_periods']
                figures[key] = result
                print(f'{rate / 1000:.0f} kHz {condition:<9} ({args.run_s:.0f} s, load avg {result["load_average_1min"]:.1f}): '
                      f'achieved {result["rate_hz"]:.1f} Hz, overruns {result["overruns"]} of {result["periods"]} '
                      f'({100 * result["overrun_fraction"]:.3f} %), jitter p50 {result["jitter_p50_us"]:.1f} / p99 '
                      f'{result["jitter_p99_us"]:.1f} / max {result["jitter_max_us"]:.0f} us, lateness p99 '
                      f'{result["late_p99_us"]:.1f} / max {result["late_max_us"]:.0f} us, step p50 '
                      f'{result["work_p50_us"]:.1f} / p99 {result["work_p99_us"]:.1f} / max {result["work_max_us"]:.0f} us '
                      f'(controller + supervisor p50 {result["control_p50_us"]:.1f} / p99 {result["control_p99_us"]:.1f} / '
                      f'max {result["control_max_us"]:.0f} us), '
                      f'worst preemption {result["worst_preemption_us"]:.0f} us '
                      f'({result["preemptions_over_20us"]} over 20 us), nose RMS x{result["accel_rms_ratio"]} of uncontrolled, '
                      f'{result["lost_records"]} records lost; periods longer than 5 / {stall} periods: '
                      f'{result["gaps_over_5_periods"]} / {result[f"gaps_over_{stall}_periods"]}, watchdog faults '
                      f'{len(result["watchdog_faults"])}' + (f' (first: {result["watchdog_faults"][0]})' if result['watchdog_faults'] else '')
                      + (f', supervisor: {result["supervisor"]}' if result['supervisor'] else '')
                      + (f'; NOT ALONE: other real-time tasks ran: {", ".join(result["other_realtime_tasks"])}'
                         if result['other_realtime_tasks'] else ''))
        print(f'loop process: {figures[key]["realtime"]}; spins the last {base.values["live.spin_fraction"]:.0%} '
              'of each period')
    print(json.dumps(figures))


if __name__ == '__main__':
    main()
