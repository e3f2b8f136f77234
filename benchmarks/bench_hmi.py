"""Benchmark of the operator panel (issue 14): click-to-stop of STOP ALL, and the live push rate.

A whole sim graph at ``--speed`` (default x1: real time, so wall-clock latencies are the machine's),
the panel started as ``acme-cell --hmi`` starts it, and Debian's chromium (headless, 800 x 480) on
the page. Times are wall clock, from just before the WebDriver click on STOP ALL to the first
``joint_states`` / ``tool_state`` sample of the bridge (read by a node in this process) showing the result:

1. *X-Y at rest*: the carriage is sent home from a jogged-away position (Home button) and STOP ALL
   is clicked while it moves at speed; stopped = both CoreXY motor velocities below 1e-4 m/s.
2. *drill off*: a one-hole job drilling (drill time 20 s), STOP ALL clicked while the drill is on;
   also the time until Z is retracted (d1 within 2 mm of its top).

Prints each trial, the median and the worst, the push rate seen by the page, then one JSON line.
``python benchmarks/bench_hmi.py [--speed S] [--moves N] [--drills N]``.
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
D1_RETRACTED_M = 0.076 - 0.002


class Watch:
    """joint_states and tool_state of the graph with their wall-clock arrival times."""

    def __init__(self, namespace):
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import JointState

        from acme_common.graph import graph_ros_args
        from acme_msgs.msg import ToolState

        self.node = Node(f'bench_hmi_{uuid.uuid4().hex[:6]}', cli_args=graph_ros_args([], namespace),
                         use_global_arguments=False)
        self.joints, self.tool = [], []         # (monotonic s, message)
        self.node.create_subscription(JointState, 'joint_states', lambda m: self.joints.append((time.monotonic(), m)),
                                      qos_profile_sensor_data)
        self.node.create_subscription(ToolState, 'tool_state', lambda m: self.tool.append((time.monotonic(), m)), 50)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def first_after(self, samples, since, predicate, timeout_s=10.0):
        """Seconds from ``since`` to the first sample after it that satisfies ``predicate`` (None: never)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for t, message in list(samples):
                if t >= since and predicate(message):
                    return t - since
            time.sleep(0.01)
        return None

    def latest_velocity(self):
        return self.joints[-1][1].velocity if self.joints else None


def _xy_at_rest(message):
    return abs(message.velocity[1]) < 1e-4 and abs(message.velocity[2]) < 1e-4


def _xy_speed(message):
    return max(abs(message.velocity[1]), abs(message.velocity[2]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--speed', type=float, default=1.0, help='sim real-time factor (default 1)')
    parser.add_argument('--moves', type=int, default=5, help='STOP ALL trials during a move (default 5)')
    parser.add_argument('--drills', type=int, default=2, help='STOP ALL trials while drilling (default 2)')
    args = parser.parse_args(argv)

    import rclpy
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import WebDriverWait

    from acme_hmi.browser import available, open_browser
    from acme_sequencer.cell import GraphProcesses

    if not available():
        print('needs /usr/bin/chromium and /usr/bin/chromedriver (apt-get install chromium chromium-driver)')
        return 2
    work = Path(tempfile.mkdtemp(prefix='bench-hmi-'))
    (work / 'programs').mkdir()
    (work / 'programs' / 'one_hole.txt').write_text('H1 231.900 260.470 -27.750 0 0\n')
    (work / 'hmi.yaml').write_text(f'hmi:\n  programs_dir: {work}/programs\n  upload_dir: {work}/uploads\n'
                                   f'  report_dir: {work}/runs\n  command_log: {work}/runs/commands.jsonl\n'
                                   f'  pin_file: {work}/hmi-pin.json\n  url_file: ""\n')
    # No PIN ships: the benchmark's engineer sets one, as acme-hmi --set-pin does on a machine.
    subprocess.run([sys.executable, '-m', 'acme_hmi.hmi_node', '--config', str(work / 'hmi.yaml'), '--set-pin'],
                   input='2468\n', text=True, check=True, capture_output=True)
    namespace = f'/acme_b{uuid.uuid4().hex[:6]}'
    graph = GraphProcesses(namespace, args.speed, str(work / 'journal'), log_dir=str(work)).start()
    rclpy.init()
    watch = Watch(namespace)
    driver = None
    moves, drills, retracts = [], [], []
    try:
        url = graph.start_panel('--config', str(work / 'hmi.yaml'), '--port', '0')
        driver = open_browser(url)
        until = WebDriverWait(driver, 60, poll_frequency=0.02).until
        state = lambda: driver.execute_script('return panel.state')   # noqa: E731
        until(lambda d: d.find_element('id', 'live').text == 'LIVE')
        driver.find_element('id', 'control').click()
        until(lambda d: state()['access']['in_control'])
        tab = lambda name: driver.find_element('css selector', f'.tab[data-screen="{name}"]').click()  # noqa: E731
        tab('jog')
        driver.execute_script('document.getElementById("pin").value = "2468"')
        driver.find_element('id', 'login').click()
        until(lambda d: state()['access']['role'] == 'engineer')
        driver.execute_script('document.getElementById("jog-speed").value = 100')

        trial = attempts = 0
        while trial < args.moves and attempts < 3 * args.moves:
            attempts += 1
            tab('jog')
            start_y = state()['joints']['y_mm']
            direction = -1 if start_y > 106.0 else 1          # away from home Y, into the longer side
            key = driver.find_element('css selector', f'.jog[data-axis="y"][data-dir="{direction}"]')
            ActionChains(driver).click_and_hold(key).perform()
            until(lambda d: abs(state()['joints']['y_mm'] - start_y) > 40.0)
            ActionChains(driver).release(key).perform()
            until(lambda d: not state()['joints']['moving'])
            tab('run')
            until(lambda d: d.find_element('id', 'home').is_enabled())
            homing_from = time.monotonic()
            driver.find_element('id', 'home').click()
            # At speed, or (a short move on a loaded host) home already done: then try again from a new jog.
            until(lambda d: (watch.latest_velocity() is not None and _xy_speed(watch.joints[-1][1]) > 0.02)
                  or (time.monotonic() - homing_from > 2.0 and not state()['joints']['moving']))
            if _xy_speed(watch.joints[-1][1]) <= 0.02:
                continue
            clicked = time.monotonic()
            driver.find_element('id', 'stop-all').click()
            stopped = watch.first_after(watch.joints, clicked, _xy_at_rest)
            moves.append(stopped)
            trial += 1
            print(f'move trial {trial}: X-Y at rest {stopped * 1e3:.0f} ms after the click' if stopped is not None
                  else f'move trial {trial}: X-Y never at rest')
            until(lambda d: not state()['joints']['moving'])

        tab('jog')
        driver.find_element('id', 'opt-drill').clear()
        driver.find_element('id', 'opt-drill').send_keys('20')
        driver.find_element('id', 'save-settings').click()
        until(lambda d: state()['options']['drill_time_s'] == 20)
        for trial in range(args.drills):
            tab('run')
            driver.find_element('id', 'home').click()
            until(lambda d: not state()['fault'] and not state()['joints']['moving'] and state()['job']['status'] != 'running')
            tab('job')
            until(lambda d: d.find_elements('css selector', '#programs button[data-name="one_hole.txt"]'))[0].click()
            panel_id = driver.find_element('id', 'panel-id')
            panel_id.clear()
            panel_id.send_keys(f'BENCH-{uuid.uuid4().hex[:6]}')
            tab('run')
            until(lambda d: d.find_element('id', 'start').is_enabled())
            driver.find_element('id', 'start').click()
            until(lambda d: d.find_elements('css selector', '#dialog-buttons button[data-choice="go"]'))[0].click()
            until(lambda d: d.find_element('id', 'confirm').is_enabled())
            driver.find_element('id', 'confirm').click()
            WebDriverWait(driver, 120, poll_frequency=0.02).until(lambda d: watch.tool and watch.tool[-1][1].drill_on)
            clicked = time.monotonic()
            driver.find_element('id', 'stop-all').click()
            off = watch.first_after(watch.tool, clicked, lambda m: not m.drill_on)
            up = watch.first_after(watch.joints, clicked, lambda m: m.position[0] >= D1_RETRACTED_M, 30.0)
            drills.append(off)
            retracts.append(up)
            print(f'drill trial {trial + 1}: drill off {off * 1e3:.0f} ms, Z retracted {up:.2f} s after the click')
            until(lambda d: state()['job']['status'] != 'running')

        count0 = driver.execute_script('return [panel.stateCount, performance.now()]')
        time.sleep(3.0)
        count1 = driver.execute_script('return [panel.stateCount, performance.now()]')
        push_hz = (count1[0] - count0[0]) / (count1[1] - count0[1]) * 1e3
    finally:
        if driver is not None:
            driver.quit()
        watch.executor.shutdown()
        rclpy.try_shutdown()
        graph.stop()

    def summary(values):
        done = [v for v in values if v is not None]
        return (statistics.median(done) if done else None, max(done) if done else None, len(values) - len(done))

    move_median, move_worst, move_missed = summary(moves)
    drill_median, drill_worst, drill_missed = summary(drills)
    retract_median, retract_worst, _ = summary(retracts)
    print(f'\nSTOP ALL click to X-Y at rest (sim x{args.speed:g}): median {move_median * 1e3:.0f} ms, '
          f'worst {move_worst * 1e3:.0f} ms over {len(moves)} moves' + (f', {move_missed} never' if move_missed else ''))
    print(f'STOP ALL click to drill off: median {drill_median * 1e3:.0f} ms, worst {drill_worst * 1e3:.0f} ms; '
          f'Z retracted: median {retract_median:.2f} s, worst {retract_worst:.2f} s over {len(drills)} holes')
    print(f'state pushed to the page at {push_hz:.1f} Hz')
    figures = {'sim_real_time_factor': args.speed,
               'stop_to_xy_rest_median_ms': round(move_median * 1e3, 1), 'stop_to_xy_rest_worst_ms': round(move_worst * 1e3, 1),
               'stop_to_drill_off_median_ms': round(drill_median * 1e3, 1),
               'stop_to_drill_off_worst_ms': round(drill_worst * 1e3, 1),
               'stop_to_z_retracted_worst_s': round(retract_worst, 2), 'missed_stops': move_missed + drill_missed,
               'push_rate_hz': round(push_hz, 1)}
    print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
