"""Benchmark of the vibration control loop on this machine.

Prints, for a person: each controller's cost per step (us; Python and the compiled step), the closed-loop lockstep simulation's
real-time factor at 10 kHz (the synthetic drilling case, 11 s), and the live real-time loop's
achieved rate with jitter p50 / p99 / max and its overruns at 5 and 10 kHz; then ONE JSON line.

    .venv/bin/python benchmarks/bench_avc.py [--live-s 2.0]
"""
import argparse
import json
import os
import threading
import time

import numpy as np

from acme_avc import compiled
from acme_avc.cases import thesis_cases
from acme_avc.closed_loop import simulate
from acme_avc.loop import build_sim_loop
from acme_avc.settings import AvcSettings, build_controllers, build_plant


def controller_cost_us(controller, steps=50000):
    """Mean wall time of one controller step, us."""
    rng = np.random.default_rng(0)
    accel = rng.normal(0.0, 5.0, steps).tolist()
    stroke = rng.normal(0.0, 1e-3, steps).tolist()
    controller.reset()
    step = controller.step
    start = time.perf_counter()
    for a, s in zip(accel, stroke):
        step(a, s)
    return (time.perf_counter() - start) / steps * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--live-s', type=float, default=2.0, help='length of each live run, s')
    args = parser.parse_args()
    figures = {'cpu_count': os.cpu_count(), 'load_average_1min': round(os.getloadavg()[0], 2)}
    settings = AvcSettings.from_flat({'rate_hz': 10000.0})
    plant = build_plant(settings)
    controllers = build_controllers(settings, plant)
    print(f'machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} (others share it)')
    print(f'controller cost per step (one call; {compiled.describe("auto")}):')
    print(f'  {"":<22}{"Python":>10}{"compiled":>10}')
    for kind, controller in controllers.items():
        cost = controller_cost_us(controller)
        fast = controller_cost_us(compiled.compile_controller(controller)) if compiled.available() else float('nan')
        figures[f'{kind}_step_us'] = round(cost, 3)
        figures[f'{kind}_compiled_step_us'] = round(fast, 3)
        print(f'  {kind:<22}{cost:7.2f} us{fast:7.2f} us')

    case = next(c for c in thesis_cases() if c.name == 'drilling')
    t = case.time(plant.dt_s)
    load = case.load(t)
    start = time.perf_counter()
    simulate(plant, controllers['velocity_fb_tone_ff'], load, settings.limits, settings.sensors)
    wall = time.perf_counter() - start
    figures['sim_10khz_real_time_factor'] = round(case.duration_s / wall, 2)
    figures['sim_10khz_step_us'] = round(wall / len(t) * 1e6, 2)
    print(f'closed-loop lockstep at 10 kHz, {case.duration_s:.0f} s of drilling: {wall:.2f} s wall, '
          f'{case.duration_s / wall:.1f}x real time ({wall / len(t) * 1e6:.1f} us per sample, plant + '
          f'damper + sensors + controller)')

    for rate in (5000.0, 10000.0):
        live = AvcSettings.from_flat({'rate_hz': rate, 'mode': 'live', 'sim_load_case': 'sine'})
        live_plant = build_plant(live)
        controller = build_controllers(live, live_plant, kinds=('velocity_fb_tone_ff',))['velocity_fb_tone_ff']
        loop = build_sim_loop(live, live_plant, controller)
        loop.set_engaged(True)
        timing = loop.run_live(threading.Event(), max_periods=int(args.live_s * rate))
        key = f'live_{int(rate / 1000)}khz'
        figures.update({f'{key}_rate_hz': round(timing.rate_hz, 1), f'{key}_jitter_p50_us': round(1e6 * timing.jitter_p50_s, 2),
                        f'{key}_jitter_p99_us': round(1e6 * timing.jitter_p99_s, 2),
                        f'{key}_jitter_max_us': round(1e6 * timing.jitter_max_s, 1), f'{key}_overruns': timing.overruns})
        print(f'live loop at {rate / 1000:.0f} kHz ({args.live_s:.1f} s, velocity_fb_tone_ff on the simulated damper, '
              f'{loop.step_implementation} step, in this process without real-time set-up): '
              f'achieved {timing.rate_hz:.0f} Hz, period jitter p50 {1e6 * timing.jitter_p50_s:.1f} us, '
              f'p99 {1e6 * timing.jitter_p99_s:.1f} us, max {1e6 * timing.jitter_max_s:.0f} us, '
              f'{timing.overruns} overruns of {timing.periods} periods')
    print(json.dumps(figures))


if __name__ == '__main__':
    main()
