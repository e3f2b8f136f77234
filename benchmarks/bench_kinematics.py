"""Kinematics figures: batch IPK throughput (both kinematic models), the per-pose Python loop, the service round trip.

The round trip is measured between two processes: the `kinematics` node runs as its own process
(the installed console script) and this process calls kinematics/ipk from a client node.
Prints the figures, then one JSON line of them.
"""
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

import acme_kinematics as ak
from acme_common.domain import isolate_ros_domain
from acme_common.processes import start_child

BATCH_SIZE = 1_000_000
LOOP_SIZE = 20_000
ROUND_TRIPS = 500


def random_reachable_poses(n, seed=0, geometry=ak.Geometry()):
    rng = np.random.default_rng(seed)
    low, high = ak.JointLimits().bounds()
    c = rng.uniform(low, high, size=(n, 5))
    q = np.column_stack([c[:, 0], *ak.xy_to_motors(c[:, 1], c[:, 2]), c[:, 3], c[:, 4]])
    return ak.fpk_closed_form(q, geometry)


def best_rate(fn, count, repeats=3):
    best = min(_timed(fn) for _ in range(repeats))
    return count / best


def _timed(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def service_round_trip_ms():
    import rclpy
    import rclpy.executors
    from acme_common.conversions import matrix_to_pose
    from acme_msgs.srv import InverseKinematics

    isolate_ros_domain()
    namespace = f'/bench_kinematics_{os.getpid()}'
    server = start_child([os.path.join(os.path.dirname(sys.executable), 'acme-kinematics'),
                          '--ros-args', '-r', f'__ns:={namespace}', '--log-level', 'warn'])
    rclpy.init()
    node = rclpy.create_node('bench_client', namespace=namespace)
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        client = node.create_client(InverseKinematics, 'kinematics/ipk')
        if not client.wait_for_service(timeout_sec=30.0):
            raise RuntimeError('kinematics node did not come up')
        request = InverseKinematics.Request(pose=matrix_to_pose(ak.fpk(ak.HOME_Q)))
        done = threading.Event()
        latencies = []
        for i in range(ROUND_TRIPS + 20):
            done.clear()
            start = time.perf_counter()
            future = client.call_async(request)
            future.add_done_callback(lambda _: done.set())
            if not done.wait(timeout=5.0):
                raise RuntimeError('kinematics/ipk did not answer within 5 s')
            if i >= 20:  # the first calls warm up discovery and caches
                latencies.append((time.perf_counter() - start) * 1e3)
        return np.percentile(latencies, [50, 99])
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown()
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:     # a node that does not stop is killed, never left running
            server.kill()
            server.wait()


def main():
    poses = random_reachable_poses(BATCH_SIZE)
    batch_rate = best_rate(lambda: ak.ipk(poses), BATCH_SIZE)
    gimbal = ak.Geometry(model='gimbal')
    gimbal_poses = random_reachable_poses(BATCH_SIZE, geometry=gimbal)
    gimbal_rate = best_rate(lambda: ak.ipk(gimbal_poses, geometry=gimbal), BATCH_SIZE)
    del gimbal_poses
    few = poses[:LOOP_SIZE]
    loop_rate = best_rate(lambda: [ak.ipk(T) for T in few], LOOP_SIZE, repeats=1)
    p50, p99 = service_round_trip_ms()
    print(f'batch IPK (checked, {BATCH_SIZE:,} poses): {batch_rate:,.0f} poses/s (target >= 1,000,000)')
    print(f'  the same, gimbal model:              {gimbal_rate:,.0f} poses/s')
    print(f'per-pose Python loop:                  {loop_rate:,.0f} poses/s')
    print(f'ipk service round trip, two processes: p50 {p50:.3f} ms, p99 {p99:.3f} ms (target p50 <= 2 ms)')
    print(json.dumps({'ipk_batch_poses_per_s': round(batch_rate), 'ipk_batch_gimbal_poses_per_s': round(gimbal_rate),
                      'ipk_loop_poses_per_s': round(loop_rate),
                      'ipk_service_p50_ms': round(p50, 3), 'ipk_service_p99_ms': round(p99, 3)}))


if __name__ == '__main__':
    main()
