"""Serial backend: full read-write cycle time against the emulated servo bus and I/O board over ptys.

The backend runs one worker per device: a servo cycle (Sync Read of 4 servos + Sync Write of their
goals) and an I/O-board cycle (one SetOutputs/Status exchange). Both are timed as the workers run
them; the full read-write cycle of the machine is the slower of the two (they run in parallel).
The emulators run in a child process, so the CPU share printed is the backend's alone. Also times
the two exchanges alone, without the backend. Figures are for a person; the last line is one JSON
object with units in the keys.

    .venv/bin/python benchmarks/bench_serial.py [--seconds 3] [--period-ms 2]
"""
import argparse
import json
import multiprocessing
import statistics
import tempfile
import time

import numpy as np

from acme_hw_bridge import backend as api
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.dynamixel import BridgePortHandler, DynamixelBus, DynamixelCommError, OperatingMode
from acme_hw_bridge.serial.emulators.testing import emulated_machine
from acme_hw_bridge.serial.io_link import IoBoardLink, IoBoardTimeout
from acme_hw_bridge.serial.port import open_serial_port
from acme_hw_bridge.serial.backend import SerialBackend

SPEEDS = (0.010, 0.062, 0.062, 0.5, 0.5)


def _serve_emulators(directory, ready, stop):
    with emulated_machine(directory) as machine:
        ready.send(machine.config)
        stop.wait()


def _percentiles_ms(durations_s):
    values = np.asarray(durations_s) * 1e3
    return float(np.percentile(values, 50)), float(np.percentile(values, 99)), float(values.max())


def bench_backend(config, seconds, period_s):
    backend = SerialBackend(config.__class__(**{**config.__dict__, 'cycle_period_s': period_s}))
    backend.open()
    try:
        targets = [(0.070, 0.04, 0.22, 0.05, -0.05), (0.076, 0.0275, 0.2395, 0.0, 0.0)]
        cpu_start, wall_start = time.process_time(), time.perf_counter()
        moves = 0
        while time.perf_counter() - wall_start < seconds:
            backend.command_joints(api.JointGoal(targets[moves % 2], SPEEDS))
            moves += 1
            time.sleep(0.25)
        cpu_s, wall_s = time.process_time() - cpu_start, time.perf_counter() - wall_start
        durations = {device: backend.cycle_durations_s(device) for device in ('dynamixel', 'io_board')}
        status = backend.link_status
        cycles = min(link['cycles'] for link in status.values())
    finally:
        backend.close()
    errors = sum(link['total_errors'] for link in status.values())
    return durations, cycles, wall_s, 100.0 * cpu_s / wall_s, errors


def bench_halves(config, count):
    port = open_serial_port(config.dynamixel_port, config.dynamixel_baud_rate, config.lock_dir)
    bus = DynamixelBus(BridgePortHandler(port.serial, config.dynamixel_latency_s), config.dynamixel_servo_ids)
    bus.setup({servo_id: OperatingMode.EXTENDED_POSITION for servo_id in config.dynamixel_servo_ids}, 0.5)
    servo_s, failures = [], 0
    for _ in range(count):
        start = time.perf_counter()
        try:
            samples = bus.read_state()
        except DynamixelCommError:
            failures += 1      # a timeout on a loaded machine: counted, not timed
            continue
        bus.write_goals({servo_id: (sample.position_rad, 1.0) for servo_id, sample in samples.items()})
        servo_s.append(time.perf_counter() - start)
    port.close()
    port = open_serial_port(config.io_board_port, config.io_board_baud_rate, config.lock_dir)
    link = IoBoardLink(port.serial, config.io_board_reply_timeout_s)
    link.transact(proto.Configure(link.next_seq(), 80, 0.5))
    board_s = []
    for _ in range(count):
        start = time.perf_counter()
        try:
            link.transact(proto.SetOutputs(link.next_seq(), 0.076, 0.01, 0.0, False, False))
        except IoBoardTimeout:
            failures += 1
            continue
        board_s.append(time.perf_counter() - start)
    port.close()
    return servo_s, board_s, failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--seconds', type=float, default=3.0, help='duration of the backend run (default 3 s)')
    parser.add_argument('--period-ms', type=float, default=2.0,
                        help='cycle period of the backend for the run, ms (default 2: near back-to-back)')
    parser.add_argument('--halves', type=int, default=300, help='exchanges timed per half (default 300)')
    options = parser.parse_args()
    context = multiprocessing.get_context('spawn')
    receive, send = context.Pipe(duplex=False)
    stop = context.Event()
    with tempfile.TemporaryDirectory() as directory:
        emulators = context.Process(target=_serve_emulators, args=(directory, send, stop), daemon=True)
        emulators.start()
        config = receive.recv()
        try:
            durations, cycles, wall_s, cpu_percent, errors = bench_backend(config, options.seconds,
                                                                           options.period_ms / 1e3)
            servo_s, board_s, half_failures = bench_halves(config, options.halves)
        finally:
            stop.set()
            emulators.join(timeout=5)
    servo_cycle = _percentiles_ms(durations['dynamixel'])
    board_cycle = _percentiles_ms(durations['io_board'])
    cycle_p50, cycle_p99, cycle_max = (max(a, b) for a, b in zip(servo_cycle, board_cycle))
    servo_p50, servo_p99, _ = _percentiles_ms(servo_s)
    board_p50, board_p99, _ = _percentiles_ms(board_s)
    rate_hz = cycles / wall_s
    print(f'serial backend, {cycles} cycles per device in {wall_s:.1f} s at a {options.period_ms:g} ms period '
          f'(emulators in another process, over ptys; percentiles of the last {len(durations["io_board"])}):')
    print(f'  servo cycle (4-servo sync read + sync write): p50 {servo_cycle[0]:.2f} ms, p99 {servo_cycle[1]:.2f} ms, '
          f'max {servo_cycle[2]:.2f} ms (mean {statistics.fmean(durations["dynamixel"]) * 1e3:.2f} ms)')
    print(f'  I/O-board cycle (SetOutputs -> Status): p50 {board_cycle[0]:.2f} ms, p99 {board_cycle[1]:.2f} ms, '
          f'max {board_cycle[2]:.2f} ms')
    print(f'  full read-write cycle (the slower of the two, in parallel): p50 {cycle_p50:.2f} ms, '
          f'p99 {cycle_p99:.2f} ms, max {cycle_max:.2f} ms')
    print(f'  achieved cycle rate {rate_hz:.0f} Hz per device; comm errors {errors}; '
          f'backend CPU {cpu_percent:.0f} % of one core')
    print(f'  without the backend: servo exchange p50 {servo_p50:.2f} ms, p99 {servo_p99:.2f} ms; I/O-board '
          f'exchange p50 {board_p50:.2f} ms, p99 {board_p99:.2f} ms ({half_failures} timed out, not timed)')
    print('  (a pty has no baud-rate delay: on the wire at 1 Mbit/s the servo half adds ~1 ms of bytes,'
          ' the board half ~0.6 ms at 921.6 kbit/s, plus the USB latency timer)')
    print(json.dumps({
        'serial_cycle_p50_ms': round(cycle_p50, 3), 'serial_cycle_p99_ms': round(cycle_p99, 3),
        'serial_cycle_max_ms': round(cycle_max, 3), 'serial_cycle_rate_hz': round(rate_hz, 1),
        'serial_servo_cycle_p50_ms': round(servo_cycle[0], 3), 'serial_servo_cycle_p99_ms': round(servo_cycle[1], 3),
        'serial_io_board_cycle_p50_ms': round(board_cycle[0], 3),
        'serial_io_board_cycle_p99_ms': round(board_cycle[1], 3),
        'serial_servo_exchange_alone_p50_ms': round(servo_p50, 3), 'serial_servo_exchange_alone_p99_ms': round(servo_p99, 3),
        'serial_io_board_exchange_alone_p50_ms': round(board_p50, 3), 'serial_io_board_exchange_alone_p99_ms': round(board_p99, 3),
        'serial_backend_cpu_percent': round(cpu_percent, 1), 'serial_comm_errors_count': errors,
        'serial_cycles_count': cycles}))


if __name__ == '__main__':
    main()
