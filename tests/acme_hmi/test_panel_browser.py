"""The operator panel in a real browser (Debian's chromium, headless, 800 x 480) against a whole sim graph.

One graph (bridge, kinematics, sequencer processes, sim x10) and one ``acme-hmi`` process for the
module; the tests run in file order on the same page like an operator's shift: load, a page of
another origin, a duplicated tab, a bad file, PIN lockout, a whole job (the release refused until
the cobot grips), jog, stop all, Start refused with an unfinished job, STOP while home runs, a server
restart. The test plays the cobot (its ``cobot_grip``). Screenshots of every screen go to docs/img/.
Waits are generous (a loaded 2-core machine) and poll for their condition; no sleep is an assertion.
"""
import http.server
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import pytest

from acme_hmi.browser import available, open_browser
from acme_sequencer.cell import GraphProcesses

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / 'samples'
SCREENSHOTS = ROOT / 'docs' / 'img'
SIM_SPEED = float(os.environ.get('ACME_TEST_SIM_SPEED', '10'))
JOB_HOLES = 4           # the first holes of the sample grid: a whole job in seconds at sim x10
PIN = '2468'            # set with acme-hmi --set-pin for the module (no PIN ships)
PIN_TRIES, PIN_LOCKOUT_S = 3, 30.0   # the whole job after it outlasts the lockout

pytestmark = [pytest.mark.timeout(300),
              pytest.mark.skipif(not available(), reason='needs /usr/bin/chromium and /usr/bin/chromedriver '
                                 '(make test installs them)')]


def stop(process):
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


@pytest.fixture(scope='module')
def cell(tmp_path_factory):
    """A sim graph and its panel: {'url', 'port', 'graph', 'restart_panel'}."""
    workdir = tmp_path_factory.mktemp('hmi')
    programs = workdir / 'programs'
    programs.mkdir()
    lines = (SAMPLES / 'grid_5x10.txt').read_text().splitlines()
    header = [line for line in lines if line.startswith('#')]
    rows = [line for line in lines if line and not line.startswith('#')]
    (programs / f'grid_first_{JOB_HOLES}.txt').write_text('\n'.join(header + rows[:JOB_HOLES]) + '\n')
    shutil.copy(SAMPLES / 'grid_5x10.txt', programs)
    (workdir / 'hmi.yaml').write_text(
        f'hmi:\n  programs_dir: {programs}\n  upload_dir: {workdir}/uploads\n  report_dir: {workdir}/runs\n'
        f'  command_log: {workdir}/runs/commands.jsonl\n  pin_file: {workdir}/secret/hmi-pin.json\n'
        f'  url_file: {workdir}/hmi-url\n  pin_max_tries: {PIN_TRIES}\n  pin_throttle_s: 0.2\n'
        f'  pin_lockout_s: {PIN_LOCKOUT_S}\n  engineer_idle_s: 600\n')
    set_pin = subprocess.run([sys.executable, '-m', 'acme_hmi.hmi_node', '--config', str(workdir / 'hmi.yaml'),
                              '--set-pin'], input=f'{PIN}\n', capture_output=True, text=True, timeout=60)
    assert set_pin.returncode == 0, set_pin.stderr
    namespace = f'/acme_h{uuid.uuid4().hex[:6]}'
    graph = GraphProcesses(namespace, SIM_SPEED, str(workdir / 'journal'), log_dir=str(workdir)).start()
    panel_args = ('--config', str(workdir / 'hmi.yaml'), '--port', '0')
    url = graph.start_panel(*panel_args)          # what acme-cell --hmi does
    port = int(url.rsplit(':', 1)[1].split('/')[0])
    yield {'url': url, 'port': port, 'graph': graph, 'workdir': workdir,
           'restart_panel': lambda: graph.start_panel(*panel_args[:2], '--port', str(port))}
    graph.stop()


@pytest.fixture(scope='module')
def cobot(cell):
    """The cobot as the test plays it: its grip on the graph's latched cobot_grip (a GripPublisher)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from acme_common.graph import graph_ros_args
    from acme_sequencer.cobot_grip import GripPublisher

    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node('test_cobot', cli_args=graph_ros_args([], cell['graph'].namespace), context=context,
                use_global_arguments=False)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    yield GripPublisher(node, 'test cobot')
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown(context=context)


@pytest.fixture(scope='module')
def other_origin():
    """A web server of another origin (another port of 127.0.0.1) for the hostile page; yields its base URL."""
    pages = {}

    class Handler(http.server.BaseHTTPRequestHandler):
        def do_GET(self):
            body = pages.get(self.path, '').encode()
            self.send_response(200 if body else 404)
            self.send_header('Content-Type', 'text/html')
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f'http://127.0.0.1:{server.server_address[1]}', pages
    server.shutdown()
    server.server_close()


@pytest.fixture(scope='module')
def browser(cell):
    driver = open_browser(cell['url'])
    yield driver
    driver.quit()


def wait(driver, predicate, timeout_s=90.0, message=''):
    """Poll ``predicate(driver)`` until truthy (its value), else fail with ``message``.

    An element the page re-rendered between two calls of the predicate (stale) is polled again.
    """
    from selenium.common.exceptions import StaleElementReferenceException
    from selenium.webdriver.support.ui import WebDriverWait
    return WebDriverWait(driver, timeout_s, poll_frequency=0.1,
                         ignored_exceptions=(StaleElementReferenceException,)).until(predicate, message)


def state(driver):
    return driver.execute_script('return panel.state')


def show(driver, screen):
    driver.find_element('css selector', f'.tab[data-screen="{screen}"]').click()
    wait(driver, lambda d: d.find_element('id', f'screen-{screen}').is_displayed())


def screenshot(driver, name):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    driver.save_screenshot(str(SCREENSHOTS / f'hmi-{name}.png'))


def click(driver, element_id):
    wait(driver, lambda d: d.find_element('id', element_id).is_enabled(), message=f'#{element_id} stays disabled')
    driver.find_element('id', element_id).click()


def take_control(driver):
    if not state(driver)['access']['in_control']:
        click(driver, 'control')
        wait(driver, lambda d: state(d)['access']['in_control'], message='control not granted')


def dialog_choice(driver, choice):
    """Answer the page's dialog with the button ``choice`` (waits for the dialog)."""
    button = wait(driver, lambda d: d.find_element('id', 'dialog').is_displayed() and d.find_elements(
        'css selector', f'#dialog-buttons button[data-choice="{choice}"]'), message=f'no dialog with {choice!r}')[0]
    button.click()
    wait(driver, lambda d: not d.find_element('id', 'dialog').is_displayed() or not d.find_elements(
        'css selector', f'#dialog-buttons button[data-choice="{choice}"]'))


def reply_to(driver, element_id, *choices):
    """Click ``element_id``, answer its dialogs with ``choices``; returns the toast the reply shows."""
    driver.execute_script('document.getElementById("toast").textContent = ""')
    click(driver, element_id)
    for choice in choices:
        dialog_choice(driver, choice)
    return wait(driver, lambda d: d.find_element('id', 'toast').get_attribute('textContent'),
                message=f'no reply to {element_id}')


def back_to(driver, tab):
    """Close the current tab and bring the panel's ``tab`` to the front again: a background tab's timers are
    throttled to 1 Hz, which a held jog's 100 ms jog_alive (the server's 0.5 s dead-man) cannot live with."""
    driver.close()
    driver.switch_to.window(tab)
    driver.execute_cdp_cmd('Page.bringToFront', {})
    wait(driver, lambda d: d.execute_script('return document.visibilityState') == 'visible', 30,
         'the panel tab stayed in the background')


def log_entries(cell):
    path = cell['workdir'] / 'runs' / 'commands.jsonl'
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def test_the_page_loads_live_offline_with_no_console_errors_and_44px_touch_targets(browser, cell):
    wait(browser, lambda d: d.find_element('id', 'live').text == 'LIVE', 120, 'the page never showed live data')
    counted = browser.execute_script('return [panel.stateCount, performance.now()]')
    wait(browser, lambda d: d.execute_script('return performance.now()') > counted[1] + 2000)
    now = browser.execute_script('return [panel.stateCount, performance.now()]')
    rate_hz = (now[0] - counted[0]) / (now[1] - counted[1]) * 1e3
    print(f'\nstate pushed to the page at {rate_hz:.1f} Hz (configured 15 Hz)')
    assert rate_hz > 2.0
    # Nothing but the panel's own host, and no console error.
    hosts = set()
    for entry in browser.get_log('performance'):
        message = json.loads(entry['message'])['message']
        if message['method'] in ('Network.requestWillBeSent', 'Network.webSocketCreated'):
            url = message['params'].get('request', {}).get('url') or message['params'].get('url')
            hosts.add(re.match(r'^(\w+:(//[^/]*)?)', url)[1])
    assert hosts <= {f'http://127.0.0.1:{cell["port"]}', f'ws://127.0.0.1:{cell["port"]}', 'data:'}, hosts
    # The printed URL's token moved into an HttpOnly cookie: out of the address bar and out of the scripts' reach.
    assert '?token=' in cell['url'] and browser.current_url == f'http://127.0.0.1:{cell["port"]}/'
    assert browser.execute_script('return document.cookie') == ''
    errors = [e for e in browser.get_log('browser') if e['level'] == 'SEVERE']
    assert not errors, errors
    take_control(browser)
    small = browser.execute_script('''
        const small = [];
        for (const screen of ['status', 'job', 'run', 'holes', 'jog', 'history']) {
          document.querySelector(`.tab[data-screen="${screen}"]`).click();
          for (const node of document.querySelectorAll('button, a, input, label.button')) {
            const box = node.getBoundingClientRect();
            if (box.width === 0 || node.type === 'file') continue;      // hidden, or behind its label
            if (box.width < 44 || box.height < 44) small.push(`${screen}: ${node.id || node.textContent} ${box.width}x${box.height}`);
          }
        }
        return small;''')
    assert not small, small
    show(browser, 'status')
    screenshot(browser, 'status-idle')


HOSTILE_PAGE = """<!DOCTYPE html><title>offer</title><script>
window.result = {opened: false, closed: null, img: null, upload: null};
const panel = 'http://127.0.0.1:PORT', ws = new WebSocket('ws://127.0.0.1:PORT/ws?client=hostile0123456789abcdef&name=x');
ws.onopen = () => { window.result.opened = true;
  for (const [id, command, args] of [[1, 'take_control', {}], [2, 'release', {confirmed: true}], [3, 'home', {}]])
    ws.send(JSON.stringify({type: 'command', id, command, args})); };
ws.onclose = (event) => { window.result.closed = event.code; };
const img = new Image();
img.onload = () => { window.result.img = 'loaded'; }; img.onerror = () => { window.result.img = 'refused'; };
img.src = panel + '/static/icon.svg?' + Math.random();   // not from the image cache
fetch(panel + '/api/upload?client=hostile0123456789abcdef&name=evil.txt', {method: 'PUT', mode: 'no-cors',
  credentials: 'include', body: 'A 200 250 -27.75 0 0\\n'}).then(() => { window.result.upload = 'sent'; },
  () => { window.result.upload = 'failed'; });
</script>"""


def test_a_page_of_another_origin_cannot_take_control_or_command_anything(browser, cell, other_origin):
    base, pages = other_origin
    take_control(browser)
    panel_tab = browser.current_window_handle
    pages['/offer.html'] = HOSTILE_PAGE.replace('PORT', str(cell['port']))
    browser.switch_to.new_window('tab')          # the same browser: it holds the panel's cookie
    try:
        browser.get(f'{base}/offer.html')
        result = wait(browser, lambda d: (lambda r: r if r and r['closed'] is not None and r['img'] and r['upload']
                                          else None)(d.execute_script('return window.result')),
                      message='the hostile page never finished')
        assert result['opened'] is False and result['img'] == 'refused', result
    finally:
        back_to(browser, panel_tab)
    assert state(browser)['access']['in_control']          # the panel's own tab kept control
    assert not (cell['workdir'] / 'uploads').exists()
    assert not [e for e in log_entries(cell) if e['who'].startswith('x ') or e['command'] in ('release', 'home')]


def test_a_duplicated_tab_does_not_inherit_control(browser):
    take_control(browser)
    panel_tab = browser.current_window_handle
    browser.execute_script('window.open(location.href, "_blank")')      # copies sessionStorage, as a duplicate does
    wait(browser, lambda d: len(d.window_handles) == 2)
    browser.switch_to.window([h for h in browser.window_handles if h != panel_tab][0])
    try:
        wait(browser, lambda d: d.execute_script('return panel.state !== null'), message='the copy never went live')
        access = state(browser)['access']
        assert not access['in_control'] and access['role'] == 'operator' and access['controller'], access
    finally:
        back_to(browser, panel_tab)
    assert state(browser)['access']['in_control']


def test_a_bad_file_shows_its_line_and_field(browser):
    take_control(browser)
    show(browser, 'job')
    browser.find_element('id', 'upload').send_keys(str(SAMPLES / 'bad' / 'not_a_number.txt'))
    error = wait(browser, lambda d: d.find_elements('css selector', '#preview-errors li.error'),
                 message='no error shown for not_a_number.txt')[0]
    assert (error.get_attribute('data-line'), error.get_attribute('data-field')) == ('2', 'Y')
    assert 'line 2, field Y' in error.text and 'two_fifty' in error.text
    assert not browser.find_element('id', 'start').is_enabled()
    screenshot(browser, 'job-error')
    browser.find_element('id', 'upload').send_keys(str(SAMPLES / 'bad' / 'binary.txt'))
    wait(browser, lambda d: 'binary' in d.find_element('id', 'toast').text, message='binary upload not refused')


def login_with(driver, pin):
    """Type ``pin`` and press Log in; the reply's text."""
    driver.execute_script('document.getElementById("pin").value = arguments[0]', pin)
    return reply_to(driver, 'login')


def test_wrong_pins_lock_the_engineer_login_even_for_the_right_pin(browser, cell):
    take_control(browser)
    show(browser, 'jog')
    assert not browser.find_element('id', 'pin-state').is_displayed()     # a PIN is set: the login is open
    wrong = 0
    while wrong < PIN_TRIES:
        answer = login_with(browser, '0000')
        assert 'wrong engineer PIN' in answer or 'next try in' in answer, answer   # throttled: try again
        wrong += answer.startswith('wrong engineer PIN')
    assert f'logins locked for {PIN_LOCKOUT_S:g} s' in answer
    refused = login_with(browser, PIN)
    assert 'engineer login locked for' in refused and state(browser)['access']['role'] == 'operator'
    screenshot(browser, 'pin-locked')
    refusals = [e for e in log_entries(cell) if e['command'] == 'login' and not e['ok']]
    assert len(refusals) >= PIN_TRIES + 1 and all('(127.0.0.1)' in e['who'] for e in refusals)   # with the client
    assert not any(PIN in json.dumps(e) or '0000' in json.dumps(e) for e in refusals)         # never the PIN


def test_a_whole_job_from_the_page_turns_the_holes_green_and_leaves_a_report(browser, cell, cobot):
    take_control(browser)
    show(browser, 'job')
    name = f'grid_first_{JOB_HOLES}.txt'
    wait(browser, lambda d: d.find_elements('css selector', f'#programs button[data-name="{name}"]'))[0].click()
    wait(browser, lambda d: f'{JOB_HOLES} holes' in d.find_element('id', 'preview-summary').text,
         message='no preview of the grid')
    assert len(browser.find_elements('css selector', '#job-map circle.hole')) == JOB_HOLES
    assert len(browser.find_elements('css selector', '#job-map text')) == JOB_HOLES      # the drilling order
    browser.find_element('id', 'panel-id').send_keys('WING-L-0001')
    screenshot(browser, 'job')
    show(browser, 'run')
    click(browser, 'start')
    wait(browser, lambda d: d.find_element('id', 'dialog-input').get_attribute('value') == 'WING-L-0001')
    dialog_choice(browser, 'go')                  # the panel id asked for, typed (or scanned) on the Job screen
    wait(browser, lambda d: state(d)['job']['phase'] == 'awaiting_placement', 120, 'the job never asked for placement')
    screenshot(browser, 'run')
    click(browser, 'confirm')
    show(browser, 'status')
    wait(browser, lambda d: state(d)['job']['phase'] in ('clamping', 'drilling'), 120, 'no hole drilled')
    screenshot(browser, 'status')
    show(browser, 'holes')
    wait(browser, lambda d: state(d)['job']['status'] != 'running', 240, 'the job did not finish')
    assert state(browser)['job']['status'] == 'succeeded', state(browser)['job']
    wait(browser, lambda d: len(d.find_elements('css selector', '#holes-map circle.hole.DRILLED')) == JOB_HOLES,
         message='not every hole turned green')
    browser.find_element('css selector', '#holes-map circle.hole').click()
    record = wait(browser, lambda d: 'DRILLED' in d.find_element('id', 'hole-record').get_attribute('textContent')
                  and d.find_element('id', 'hole-record'))
    screenshot(browser, 'holes')
    assert 'peak clamp' in record.get_attribute('textContent') and record.is_displayed()
    show(browser, 'run')
    # The cobot's gripper is open (ACME hangs by its vacuum alone): the release is refused, and says why.
    cobot.publish(False)
    refused = reply_to(browser, 'release', 'release')
    assert "release refused: the cobot's gripper is open (test cobot)" in refused, refused
    wait(browser, lambda d: 'gripper is open' in d.find_element('id', 'run-message').text)
    assert (state(browser)['handshake'] or {}).get('state') == 'DONE' and state(browser)['vacuum']['valve_open']
    screenshot(browser, 'release-refused')
    click(browser, 'release')
    dialog_choice(browser, 'cancel')              # asked, not confirmed: nothing sent
    assert not [e for e in log_entries(cell) if e['command'] == 'release' and e['ok']]
    cobot.publish(True)
    reply_to(browser, 'release', 'release')
    wait(browser, lambda d: (state(d)['handshake'] or {}).get('state') == 'RELEASED', 120, 'release not seen')
    show(browser, 'history')
    # The list is rendered anew on every refresh: its link's address is read in the same script that finds it.
    href = wait(browser, lambda d: d.find_element('id', 'refresh-history').click() or d.execute_script(
        'const a = document.querySelector(\'#history a.report[href$="holes.csv"]\'); return a ? a.href : null'),
        message='no report listed')
    assert 'grid_first_4--wing-l-0001' in href.lower()
    text = browser.execute_async_script(
        'const done = arguments[1]; fetch(arguments[0]).then(r => r.text()).then(done, e => done(String(e)));', href)
    assert text.startswith('index,hole_id,outcome') and text.count('DRILLED') == JOB_HOLES, text
    screenshot(browser, 'history')


def test_jog_needs_the_engineer_pin_and_stops_when_the_key_is_released(browser):
    from selenium.webdriver.common.action_chains import ActionChains

    take_control(browser)
    show(browser, 'jog')
    # The lockout of the PIN test ends after its time: poll until the set PIN is taken.
    wait(browser, lambda d: login_with(d, PIN) == 'engineer', 60, 'the engineer login stayed locked')
    wait(browser, lambda d: state(d)['access']['role'] == 'engineer')
    x_before = state(browser)['joints']['x_mm']
    key = browser.find_element('css selector', '.jog[data-axis="x"][data-dir="-1"]')
    ActionChains(browser).click_and_hold(key).perform()
    wait(browser, lambda d: state(d)['joints']['x_mm'] < x_before - 1.0, 120, 'X did not move while held')
    screenshot(browser, 'jog')
    ActionChains(browser).release(key).perform()
    wait(browser, lambda d: not state(d)['joints']['moving'], 120, 'X kept moving after the key was released')
    stopped = state(browser)
    assert stopped['jogging'] is None
    held, at = stopped['joints']['x_mm'], stopped['server_time']
    still = wait(browser, lambda d: state(d)['server_time'] > at + 1.0 and state(d))
    assert abs(still['joints']['x_mm'] - held) < 0.5


def test_stop_all_from_the_page_halts_the_drill_and_retracts(browser):
    take_control(browser)
    show(browser, 'jog')
    browser.find_element('id', 'opt-drill').clear()
    browser.find_element('id', 'opt-drill').send_keys('20')      # a long hole: stop all lands while it drills
    click(browser, 'save-settings')
    wait(browser, lambda d: state(d)['options']['drill_time_s'] == 20)
    show(browser, 'job')
    wait(browser, lambda d: d.find_elements('css selector', f'#programs button[data-name="grid_first_{JOB_HOLES}.txt"]'))[0].click()
    browser.find_element('id', 'panel-id').clear()
    browser.find_element('id', 'panel-id').send_keys('WING-L-0002')
    show(browser, 'run')
    click(browser, 'start')
    dialog_choice(browser, 'go')
    wait(browser, lambda d: state(d)['job']['phase'] == 'awaiting_placement', 60)
    click(browser, 'confirm')
    wait(browser, lambda d: (state(d)['tool'] or {}).get('drill_on'), 120, 'the drill never started')
    clicked = time.monotonic()
    browser.find_element('id', 'stop-all').click()
    wait(browser, lambda d: not state(d)['tool']['drill_on'], 60, 'the drill stayed on after stop all')
    drill_off_s = time.monotonic() - clicked
    wait(browser, lambda d: state(d)['job']['status'] != 'running', 120, 'the job went on after stop all')
    wait(browser, lambda d: state(d)['joints']['z_mm'] > 74.0 and not state(d)['joints']['moving'], 30,
         'Z not retracted after stop all')
    print(f'\nclick-to-drill-off seen on the page: {drill_off_s * 1e3:.0f} ms (sim x{SIM_SPEED:g}, '
          f'includes the page\'s {1000 / 15:.0f} ms push period)')
    log = browser.find_element('id', 'log').text
    assert 'stop_all' in log
    click(browser, 'home')
    wait(browser, lambda d: not state(d)['fault'] and not state(d)['joints']['moving'], 120,
         'a fault remains after home')
    HOME_MM.update(x=state(browser)['joints']['x_mm'], y=state(browser)['joints']['y_mm'])
    # No script error on the page along the whole shift (the refused upload's 400 is a network entry).
    errors = [e for e in browser.get_log('browser') if e['level'] == 'SEVERE' and e['source'] != 'network']
    assert not errors, errors


HOME_MM = {}     # where home put the carriage (X, Y mm), seen by the stop-all test


def test_start_is_refused_while_the_panels_job_is_unfinished_and_resume_is_offered(browser):
    take_control(browser)
    show(browser, 'job')
    wait(browser, lambda d: d.find_elements('css selector', f'#programs button[data-name="grid_first_{JOB_HOLES}.txt"]'))[0].click()
    wait(browser, lambda d: f'{JOB_HOLES} holes' in d.find_element('id', 'preview-summary').text)
    show(browser, 'run')
    click(browser, 'start')                       # the panel stopped by stop all: its job is unfinished
    input_box = wait(browser, lambda d: d.find_element('id', 'dialog-input').is_displayed()
                     and d.find_element('id', 'dialog-input'))
    input_box.clear()
    input_box.send_keys('wing-l-0002\n')         # a scanner types the id and Enter
    job = f'grid_first_{JOB_HOLES}--WING-L-0002'
    offer = wait(browser, lambda d: d.find_elements('css selector', '#dialog-buttons button[data-choice="resume"]'),
                 message='no Resume offered')[0]
    text = browser.find_element('id', 'dialog-text').text
    assert f'job {job}' in text and 'is unfinished' in text and f'Resume {job}' in offer.text, text
    assert state(browser)['job']['status'] != 'running'
    screenshot(browser, 'start-refused')
    offer.click()
    wait(browser, lambda d: state(d)['job']['phase'] == 'awaiting_placement', 120, 'the resumed job never started')
    assert state(browser)['job']['job_id'] == job
    click(browser, 'cancel')
    wait(browser, lambda d: state(d)['job']['status'] != 'running', 120, 'the resumed job did not end')


def test_stop_all_while_home_runs_stops_the_carriage_before_home(browser, cell):
    from selenium.webdriver.common.action_chains import ActionChains

    take_control(browser)
    for attempt in range(3):      # a home that ends before the click (a loaded host) is tried again from further
        show(browser, 'jog')
        browser.execute_script('const s = document.getElementById("jog-speed"); s.value = 100;')
        for axis, direction in (('x', 1), ('y', -1)):
            key = browser.find_element('css selector', f'.jog[data-axis="{axis}"][data-dir="{direction}"]')
            start = state(browser)['joints'][f'{axis}_mm']        # before the press: at x10 a jog is quick
            ActionChains(browser).click_and_hold(key).perform()
            moved = lambda d: abs(state(d)['joints'][f'{axis}_mm'] - start)   # noqa: E731
            wait(browser, lambda d: moved(d) > 25.0 or (moved(d) > 1.0 and not state(d)['joints']['moving']),
                 60, f'{axis} did not jog: {browser.find_element("id", "toast").get_attribute("textContent")}')
            ActionChains(browser).release(key).perform()
            wait(browser, lambda d: not state(d)['joints']['moving'], 60)
        show(browser, 'run')
        homes = len([e for e in log_entries(cell) if e['command'] == 'home'])
        click(browser, 'home')
        wait(browser, lambda d: state(d)['joints']['moving'] or len(
            [e for e in log_entries(cell) if e['command'] == 'home']) > homes, 60, 'home never moved')
        if len([e for e in log_entries(cell) if e['command'] == 'home']) > homes:
            continue
        browser.find_element('id', 'stop-all').click()
        wait(browser, lambda d: [e for e in log_entries(cell)[-3:] if e['command'] == 'stop_all'], 30,
             'stop all never answered')
        wait(browser, lambda d: not state(d)['joints']['moving'], 30, 'the carriage kept moving after stop all')
        joints = state(browser)['joints']
        if abs(joints['x_mm'] - HOME_MM['x']) + abs(joints['y_mm'] - HOME_MM['y']) < 5.0:
            continue              # home finished in the meantime: not the case under test
        stop = next(e for e in reversed(log_entries(cell)) if e['command'] == 'stop_all')
        assert stop['ok'], stop
        break
    else:
        pytest.fail('home always finished before stop all could be clicked')
    click(browser, 'home')
    wait(browser, lambda d: not state(d)['fault'] and not state(d)['joints']['moving'], 120)


def test_a_restarted_panel_needs_its_new_address_and_the_old_page_says_so(browser, cell):
    stop(cell['graph'].processes.pop('hmi'))
    wait(browser, lambda d: d.find_element('id', 'stale-banner').is_displayed(), 120, 'stale data not shown')
    assert browser.find_element('id', 'live').text in ('STALE', 'OFFLINE')
    url = cell['restart_panel']()
    assert url != cell['url']                      # a fresh token at every start
    banner = wait(browser, lambda d: d.find_element('id', 'access-banner').is_displayed()
                  and d.find_element('id', 'access-banner').text, 120, 'the old page never said why it stays out')
    assert 'access token required' in banner and 'new token' in banner
    assert browser.find_element('id', 'live').text != 'LIVE'
    browser.get(url)                               # the kiosk opens the new address (README: its url_file)
    wait(browser, lambda d: d.find_element('id', 'live').text == 'LIVE', 120, 'the new address did not go live')
    assert browser.current_url.endswith(':%d/' % cell['port'])
