"""The operator panel in a real browser (Debian's chromium, headless, 800 x 480) against a whole sim graph.

One graph (bridge, kinematics, sequencer processes, sim x10) and one ``acme-hmi`` process for the
module; the tests run in file order on the same page like an operator's shift: load, a bad file, a
whole job, jog, stop all, a server restart. Screenshots of every screen go to docs/img/.
Waits are generous (a loaded 2-core machine); no sleep is an assertion.
"""
import json
import os
import re
import shutil
import subprocess
import sys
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
        f'  command_log: {workdir}/runs/commands.jsonl\n  engineer_pin: "2468"\n')
    namespace = f'/acme_h{uuid.uuid4().hex[:6]}'
    graph = GraphProcesses(namespace, SIM_SPEED, str(workdir / 'journal'), log_dir=str(workdir)).start()
    panel_args = ('--config', str(workdir / 'hmi.yaml'), '--port', '0')
    url = graph.start_panel(*panel_args)          # what acme-cell --hmi does
    port = int(url.rsplit(':', 1)[1].split('/')[0])
    yield {'url': url, 'port': port, 'graph': graph,
           'restart_panel': lambda: graph.start_panel(*panel_args[:2], '--port', str(port))}
    graph.stop()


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


def test_a_whole_job_from_the_page_turns_the_holes_green_and_leaves_a_report(browser, cell):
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
    click(browser, 'release')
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
    browser.execute_script('document.getElementById("pin").value = "0000"')
    click(browser, 'login')
    wait(browser, lambda d: 'wrong engineer PIN' in d.find_element('id', 'toast').text)
    browser.execute_script('document.getElementById("pin").value = "2468"')
    click(browser, 'login')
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
    wait(browser, lambda d: not state(d)['fault'], 120, 'a fault remains after home')
    # No script error on the page along the whole shift (the refused upload's 400 is a network entry).
    errors = [e for e in browser.get_log('browser') if e['level'] == 'SEVERE' and e['source'] != 'network']
    assert not errors, errors


def test_the_page_reconnects_by_itself_after_the_server_restarts(browser, cell):
    browser.execute_script('window.__sameDocument = true')
    stop(cell['graph'].processes.pop('hmi'))
    wait(browser, lambda d: d.find_element('id', 'stale-banner').is_displayed(), 120, 'stale data not shown')
    assert browser.find_element('id', 'live').text in ('STALE', 'OFFLINE')
    cell['restart_panel']()
    wait(browser, lambda d: d.find_element('id', 'live').text == 'LIVE', 120, 'the page did not reconnect')
    assert browser.execute_script('return window.__sameDocument === true')      # no reload: the same page
    assert not browser.find_element('id', 'stale-banner').is_displayed()
