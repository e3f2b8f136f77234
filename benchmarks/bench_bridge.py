"""Benchmark of the bridge (sim backend): publish rates and jitter, command-to-motion latency, CPU share.

The bridge runs as its own process (``python -m acme_hw_bridge.bridge_node``, autostart) in a ROS
domain of its own; this process subscribes and commands like the sequencer would. Figures:

- achieved rate (Hz, from the sample stamps) and jitter (standard deviation of the wall-clock
  arrival intervals, ms) of ``joint_states``, ``clamp_force`` and ``tool_state``, at real time;
- command-to-motion latency: wall time from sending a ``move_to`` goal to the first
  ``joint_states`` that shows the joint moving (ms, median and 95th percentile), and the round
  trip of a ``drill`` (off) service call;
- the bridge process' CPU share (% of one core) at real time and at 10 x real time;
- the bounded press: peak clamp force of a guarded press to 700 N (largest ``clamp_force``
  sample from the goal to 0.3 s after the stop, Z held) over repeated presses with the HX711 at
  80 Hz and at 10 Hz, as overshoot above the target (%, worst and median), and the press time.

Run: ``.venv/bin/python benchmarks/bench_bridge.py [--seconds 4]``. Ends with one JSON line.
"""
import argparse
import contextlib
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

from acme_common.domain import isolate_ros_domain
from acme_common.processes import start_child

NAMESPACE = '/acme_bench'
CLOCK_TICKS_S = os.sysconf('SC_CLK_TCK')


PRESS_TARGET_N = 700.0


def start_bridge(real_time_factor, load_cell_rate_hz=80.0):
    return start_child(
        [sys.executable, '-m', 'acme_hw_bridge.bridge_node', '--ros-args', '-r', f'__ns:={NAMESPACE}',
         '-r', f'/clock:={NAMESPACE}/clock', '-p', 'autostart:=true',
         '-p', f'sim.real_time_factor:={real_time_factor}', '-p', 'sim.panel_contact_d1_m:=0.07',
         '-p', f'sim.load_cell_rate_hz:={load_cell_rate_hz}'],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS_S   # utime + stime


def stop(process):
    process.terminate()
    try:
        process.wait(10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


class Probe:
    """Subscriber/commander node spun in a background thread."""

    def __init__(self):
        import rclpy
        from acme_sequencer.action_client import LockedActionClient   # rclpy's send/response race
        from rclpy.executors import SingleThreadedExecutor
        from acme_msgs.action import MoveTo
        from acme_msgs.msg import ClampForce, ToolState
        from sensor_msgs.msg import JointState
        from std_srvs.srv import SetBool

        self.rclpy, self.MoveTo, self.JointState, self.SetBool = rclpy, MoveTo, JointState, SetBool
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('bridge_bench', namespace=NAMESPACE, context=self.context)
        self.lock = threading.Lock()
        self.arrivals = {'joint_states': [], 'clamp_force': [], 'tool_state': []}
        self.latest_joints = None
        self.forces = []          # (wall arrival, N) of every clamp_force sample
        self.joints_event = threading.Condition(self.lock)
        for topic, msg_type in (('joint_states', JointState), ('clamp_force', ClampForce), ('tool_state', ToolState)):
            self.node.create_subscription(msg_type, topic, self._keep(topic), 100)
        self.move_client = LockedActionClient(self.node, MoveTo, 'move_to')
        self.drill_client = self.node.create_client(SetBool, 'drill')
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _keep(self, topic):
        def callback(msg):
            now = time.monotonic()
            stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            with self.lock:
                self.arrivals[topic].append((now, stamp))
                if topic == 'clamp_force' and not msg.stale:
                    self.forces.append((now, msg.force))
                if topic == 'joint_states':
                    self.latest_joints = (now, msg)
                    self.joints_event.notify_all()
        return callback

    def wait_ready(self, timeout_s=30.0):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                ready = self.latest_joints is not None
            if ready and self.move_client.server_is_ready() and self.drill_client.service_is_ready():
                return
            time.sleep(0.05)
        raise RuntimeError('bridge did not come up within 30 s')

    def clear(self):
        with self.lock:
            for values in self.arrivals.values():
                values.clear()

    def rates(self):
        with self.lock:
            arrivals = {k: list(v) for k, v in self.arrivals.items()}
        result = {}
        for topic, values in arrivals.items():
            walls = np.array([w for w, _ in values])
            stamps = np.unique([s for _, s in values])
            rate = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 2 else 0.0
            jitter = float(np.std(np.diff(walls))) if len(walls) > 2 else 0.0
            result[topic] = (rate, jitter)
        return result

    def _wait_future(self, future, timeout_s=10.0):
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        if not done.wait(timeout_s):
            raise RuntimeError('no answer from the bridge')
        return future.result()

    def move_z(self, d1_target, stop_at_clamp_force=0.0):
        goal = self.MoveTo.Goal(mode=self.MoveTo.Goal.JOINT, stop_at_clamp_force=stop_at_clamp_force,
                                joint_target=self.JointState(name=['acme_z'], position=[d1_target]))
        handle = self._wait_future(self.move_client.send_goal_async(goal))
        return self._wait_future(handle.get_result_async(), timeout_s=60.0).result

    def press_peak(self, target_n):
        """Guarded press to ``target_n`` from the retracted Z: (peak clamp force N, wall s), then retract."""
        sent = time.monotonic()
        result = self.move_z(0.060, target_n)
        duration = time.monotonic() - sent
        time.sleep(0.3)
        with self.lock:
            peak = max(force for wall, force in self.forces if wall >= sent)
        if not result.success:
            raise RuntimeError(f'press failed: {result.message}')
        self.move_z(0.076)
        return peak, duration

    def motion_latency_s(self, d1_target):
        """Send a Z move; wall time until a joint_states shows Z moving; waits for the result."""
        goal = self.MoveTo.Goal(mode=self.MoveTo.Goal.JOINT,
                                joint_target=self.JointState(name=['acme_z'], position=[d1_target]))
        sent = time.monotonic()
        handle_future = self.move_client.send_goal_async(goal)
        moving_at = None
        with self.lock:
            while moving_at is None and time.monotonic() - sent < 5.0:
                arrived, msg = self.latest_joints
                if arrived > sent and abs(msg.velocity[0]) > 0.0:
                    moving_at = arrived
                else:
                    self.joints_event.wait(0.1)
        handle = self._wait_future(handle_future)
        self._wait_future(handle.get_result_async(), timeout_s=30.0)
        if moving_at is None:
            raise RuntimeError('Z did not move within 5 s')
        return moving_at - sent

    def service_round_trip_s(self):
        sent = time.monotonic()
        self._wait_future(self.drill_client.call_async(self.SetBool.Request(data=False)))
        return time.monotonic() - sent

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.shutdown(context=self.context)


def measure_cpu(process, seconds):
    start_cpu, start_wall = cpu_seconds(process.pid), time.monotonic()
    time.sleep(seconds)
    return 100.0 * (cpu_seconds(process.pid) - start_cpu) / (time.monotonic() - start_wall)


@contextlib.contextmanager
def running_bridge(real_time_factor, load_cell_rate_hz=80.0):
    """A bridge process at ``real_time_factor`` and a probe on it, warmed up and with counts cleared."""
    bridge = start_bridge(real_time_factor, load_cell_rate_hz)
    probe = Probe()
    try:
        probe.wait_ready()
        time.sleep(0.5)
        probe.clear()
        yield bridge, probe
    finally:
        probe.close()
        stop(bridge)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=4.0, help='measurement window per figure, s')
    parser.add_argument('--moves', type=int, default=10, help='moves for the latency figure')
    parser.add_argument('--presses', type=int, default=8, help='guarded presses per load-cell rate')
    args = parser.parse_args()
    isolate_ros_domain()

    with running_bridge(1.0) as (bridge, probe):
        cpu_real_time = measure_cpu(bridge, args.seconds)
        rates = probe.rates()
        latencies = [probe.motion_latency_s(0.070 if i % 2 == 0 else 0.076) for i in range(args.moves)]
        round_trips = [probe.service_round_trip_s() for _ in range(20)]
    with running_bridge(10.0) as (bridge, probe):
        cpu_fast = measure_cpu(bridge, args.seconds)
        fast_rates = probe.rates()
    presses = {}
    for rate_hz in (80.0, 10.0):
        # x2 sim speed: the press is sim-timed, and the wall time per press stays short.
        with running_bridge(2.0, rate_hz) as (bridge, probe):
            presses[rate_hz] = [probe.press_peak(PRESS_TARGET_N) for _ in range(args.presses)]

    latency_ms = 1e3 * np.asarray(latencies)
    round_trip_ms = 1e3 * np.asarray(round_trips)
    print(f'bridge benchmark (sim backend, own process; load average {os.getloadavg()[0]:.1f} on '
          f'{os.cpu_count()} cores)')
    print('  at real time:')
    for topic, (rate, jitter) in rates.items():
        print(f'    {topic:13s} {rate:7.2f} Hz (sample stamps), arrival jitter {1e3 * jitter:6.2f} ms')
    print(f'    command-to-motion latency (move_to goal -> joint_states moving): median '
          f'{np.median(latency_ms):.1f} ms, p95 {np.percentile(latency_ms, 95):.1f} ms over {len(latencies)} moves')
    print(f'    drill service round trip: median {np.median(round_trip_ms):.2f} ms')
    print(f'    bridge CPU share: {cpu_real_time:.1f} % of one core')
    print('  at 10 x real time (rates in sim time; joint_states is capped by max_loop_rate_hz):')
    for topic, (rate, _) in fast_rates.items():
        print(f'    {topic:13s} {rate:7.2f} Hz')
    print(f'    bridge CPU share: {cpu_fast:.1f} % of one core')
    overshoot = {}
    print(f'  bounded press to {PRESS_TARGET_N:.0f} N (peak clamp_force sample; sim contact stiffness 2.77e6 N/m):')
    for rate_hz, runs in presses.items():
        percent = np.array([100.0 * (peak / PRESS_TARGET_N - 1.0) for peak, _ in runs])
        wall = np.array([duration for _, duration in runs]) * 2.0   # sim s at x2
        overshoot[rate_hz] = (float(percent.max()), float(np.median(percent)), float(np.median(wall)))
        print(f'    HX711 {rate_hz:4.0f} Hz: overshoot worst {percent.max():.2f} %, median {np.median(percent):.2f} % '
              f'over {len(runs)} presses (limit 5 %); press from 6 mm above contact {np.median(wall):.2f} s sim')
    print(json.dumps({
        'joint_states_rate_hz': round(rates['joint_states'][0], 2),
        'joint_states_jitter_ms': round(1e3 * rates['joint_states'][1], 3),
        'clamp_force_rate_hz': round(rates['clamp_force'][0], 2),
        'clamp_force_jitter_ms': round(1e3 * rates['clamp_force'][1], 3),
        'tool_state_rate_hz': round(rates['tool_state'][0], 2),
        'command_to_motion_latency_p50_ms': round(float(np.median(latency_ms)), 2),
        'command_to_motion_latency_p95_ms': round(float(np.percentile(latency_ms, 95)), 2),
        'drill_service_round_trip_p50_ms': round(float(np.median(round_trip_ms)), 3),
        'bridge_cpu_share_real_time_percent': round(cpu_real_time, 1),
        'bridge_cpu_share_10x_percent': round(cpu_fast, 1),
        'joint_states_rate_10x_sim_hz': round(fast_rates['joint_states'][0], 2),
        'clamp_force_rate_10x_sim_hz': round(fast_rates['clamp_force'][0], 2),
        'press_overshoot_80hz_worst_percent': round(overshoot[80.0][0], 2),
        'press_overshoot_80hz_median_percent': round(overshoot[80.0][1], 2),
        'press_overshoot_10hz_worst_percent': round(overshoot[10.0][0], 2),
        'press_overshoot_10hz_median_percent': round(overshoot[10.0][1], 2),
        'press_time_80hz_s': round(overshoot[80.0][2], 2),
        'press_time_10hz_s': round(overshoot[10.0][2], 2),
    }))


if __name__ == '__main__':
    main()
