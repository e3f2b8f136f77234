"""The panel's access rules, command log, upload checks and program folder (no ROS, no browser)."""
import json
from pathlib import Path

import pytest

from acme_hmi.access import AccessError, CommandLog, ControlDesk, UploadError, check_upload, sanitise_file_name
from acme_hmi.pin import PinError, PinFile, PinThrottle
from acme_hmi.programs import ProgramFolder, error_location, preview_job
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import JobRequest, MachineLimits

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'


class Clock:
    """A clock the test steps (s)."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


@pytest.fixture
def pin_file(tmp_path):
    pins = PinFile(tmp_path / 'secret' / 'hmi-pin.json')
    pins.store('1234')
    return pins


@pytest.fixture
def clock():
    return Clock()


def desk_of(pin_file, clock, **options):
    return ControlDesk(pin_file, PinThrottle(options.pop('max_tries', 5), options.pop('throttle_s', 1.0),
                                             options.pop('lockout_s', 60.0)), clock=clock, **options)


def test_one_client_in_control_others_read_only_and_stop_all_from_anyone(pin_file, clock):
    desk = desk_of(pin_file, clock)
    desk.connect('a', 'tablet')
    desk.connect('b', 'pi')
    with pytest.raises(AccessError, match='take control first'):
        desk.check('a', 'start')
    desk.check('a', 'stop_all')                          # a stop is never locked out
    assert desk.take_control('a') == (True, 'in control')
    desk.check('a', 'start')
    with pytest.raises(AccessError, match='tablet is in control'):
        desk.check('b', 'start')
    desk.check('b', 'stop_all')
    desk.disconnect('a')                                 # the last connection of the holder hands control back
    assert desk.view('b')['controller'] is None


def test_taking_control_asks_the_holder_who_hands_over_or_keeps_it(pin_file, clock):
    desk = desk_of(pin_file, clock, takeover_timeout_s=10.0)
    desk.connect('a', 'tablet')
    desk.connect('b', 'pi')
    desk.take_control('a')
    granted, message = desk.take_control('b')
    assert not granted and 'tablet is asked' in message and desk.view('a')['in_control']
    assert desk.view('a')['asked_by'] == 'pi' and desk.view('b')['waiting_for'] == 'tablet'
    assert desk.answer_request('a', hand_over=False) == 'control kept; pi was told'
    assert desk.view('a')['in_control'] and desk.view('b')['notice'] == 'tablet keeps control'
    with pytest.raises(AccessError, match='no request'):
        desk.answer_request('b', True)                   # only the holder answers, and only a request
    desk.take_control('b')
    assert desk.answer_request('a', hand_over=True) == 'control handed over to pi'
    assert desk.view('b')['in_control'] and not desk.view('a')['in_control']
    assert any('control taken over from tablet' in what for _, what in desk.events)


def test_an_unanswered_request_passes_control_after_the_timeout(pin_file, clock):
    desk = desk_of(pin_file, clock, takeover_timeout_s=10.0)
    desk.connect('a', 'tablet')
    desk.connect('b', 'pi')
    desk.take_control('a')
    desk.take_control('b')
    clock.now += 9.9
    assert desk.view('a')['in_control'] and desk.view('b')['request_left_s'] == pytest.approx(0.1)
    clock.now += 0.2
    assert desk.view('b')['in_control'] and desk.view('a')['asked_by'] is None
    assert 'no answer within 10 s' in desk.events[-1][1]


def test_a_holder_that_left_hands_over_at_once(pin_file, clock):
    desk = desk_of(pin_file, clock)
    desk.connect('a', 'tablet')
    desk.connect('b', 'pi')
    desk.take_control('a')
    desk.take_control('b')
    desk.disconnect('a')
    assert desk.view('b')['in_control']


def test_jog_and_settings_need_the_engineer_pin(pin_file, clock):
    desk = desk_of(pin_file, clock)
    desk.connect('a')
    desk.take_control('a')
    with pytest.raises(AccessError, match='engineer only'):
        desk.check('a', 'jog_start')
    with pytest.raises(AccessError, match='wrong engineer PIN'):
        desk.login('a', '0000')
    clock.now += 1.0
    desk.login('a', '1234')
    desk.check('a', 'jog_start')
    desk.check('a', 'settings')
    desk.logout('a')
    with pytest.raises(AccessError):
        desk.check('a', 'settings')


def engineer_at_desk(pin_file, clock):
    """A desk whose client 'a' is in control and engineer (idle time 60 s)."""
    desk = desk_of(pin_file, clock, engineer_idle_s=60.0)
    desk.connect('a')
    desk.take_control('a')
    desk.login('a', '1234')
    return desk


def test_the_engineer_role_ends_after_the_idle_time(pin_file, clock):
    desk = engineer_at_desk(pin_file, clock)
    clock.now += 59.0
    desk.check('a', 'jog_start')                       # a command is activity: the idle time starts again
    clock.now += 59.0
    assert desk.view('a')['role'] == 'engineer'
    clock.now += 2.0
    assert desk.view('a')['role'] == 'operator'
    with pytest.raises(AccessError, match='engineer only'):
        desk.check('a', 'jog_start')


def test_an_idle_engineer_is_told_the_session_ended(pin_file, clock):
    desk = engineer_at_desk(pin_file, clock)
    clock.now += 61.0
    with pytest.raises(AccessError, match='engineer session ended after 60 s idle'):
        desk.check('a', 'settings')


def test_wrong_pins_are_throttled_then_locked_out_for_every_client(pin_file, clock):
    desk = desk_of(pin_file, clock, max_tries=3, throttle_s=1.0, lockout_s=60.0)
    for client in ('a', 'b'):
        desk.connect(client)
    with pytest.raises(AccessError, match='wrong engineer PIN$'):
        desk.login('a', '0000')
    with pytest.raises(AccessError, match='next try in 1.0 s'):
        desk.login('b', '1234')                          # another client gets no fresh tries
    clock.now += 1.0
    with pytest.raises(AccessError, match='wrong engineer PIN$'):
        desk.login('b', '1111')
    clock.now += 1.5
    with pytest.raises(AccessError, match='next try in 0.5 s'):   # the wait doubles
        desk.login('a', '1234')
    clock.now += 0.5
    with pytest.raises(AccessError, match=r'wrong engineer PIN \(logins locked for 60 s\)'):
        desk.login('a', '2222')
    with pytest.raises(AccessError, match='locked for 60 s more after 3 wrong PINs'):
        desk.login('a', '1234')                          # the right PIN too, while locked
    clock.now += 60.0
    desk.login('a', '1234')
    assert desk.view('a')['role'] == 'engineer'


def test_no_pin_ships_and_the_engineer_screens_stay_locked_until_one_is_set(tmp_path, clock):
    pins = PinFile(tmp_path / 'hmi-pin.json')
    desk = desk_of(pins, clock)
    desk.connect('a')
    assert desk.view('a')['pin_set'] is False
    with pytest.raises(AccessError, match='no engineer PIN set .*acme-hmi --set-pin'):
        desk.login('a', '2468')
    pins.store('97531')
    desk.login('a', '97531')
    assert desk.view('a')['pin_set'] and desk.view('a')['role'] == 'engineer'


def test_the_pin_file_holds_a_salted_scrypt_hash_only(tmp_path):
    pins = PinFile(tmp_path / 'a' / 'pin.json')
    pins.store('4711')
    record = json.loads(pins.path.read_text())
    assert record['kdf'] == 'scrypt' and len(bytes.fromhex(record['salt'])) == 16 and '4711' not in pins.path.read_text()
    assert pins.path.stat().st_mode & 0o777 == 0o600
    assert pins.matches('4711') and not pins.matches('4712')
    salt = record['salt']
    pins.store('4711')
    assert json.loads(pins.path.read_text())['salt'] != salt          # a fresh salt each time
    with pytest.raises(PinError, match='4 to 32 printable characters'):
        pins.store('12')
    pins.path.write_text('{"kdf": "md5"}')
    with pytest.raises(PinError, match='not a PIN file written by acme-hmi --set-pin'):
        pins.matches('4711')


def test_command_log_records_who_when_and_the_answer(tmp_path):
    log = CommandLog(tmp_path / 'log' / 'commands.jsonl', keep=2)
    log.record('pi', 'operator', 'start', True, 'job sent', {'panel_id': 'P1'})
    log.record('tablet', 'engineer', 'jog_start', False, 'engineer only')
    log.record('pi', 'operator', 'stop_all', True, 'stopped')
    lines = [json.loads(line) for line in (tmp_path / 'log' / 'commands.jsonl').read_text().splitlines()]
    assert [e['command'] for e in lines] == ['start', 'jog_start', 'stop_all']     # the file keeps all
    assert lines[0]['who'] == 'pi' and lines[0]['args'] == {'panel_id': 'P1'} and lines[0]['utc'].endswith('Z')
    assert [e['command'] for e in log.recent()] == ['stop_all', 'jog_start']      # memory keeps the last ones


def test_a_command_log_that_cannot_be_written_keeps_the_entry_and_says_why():
    log = CommandLog('/dev/full')                        # every write: ENOSPC, as on a full disk
    entry = log.record('pi', 'operator', 'home', True, 'homed')
    assert entry['message'] == 'homed' and 'No space left on device' in entry['log_error']
    assert log.recent()[0]['command'] == 'home'


@pytest.mark.parametrize('name, expected', [
    ('grid.txt', 'grid.txt'), ('../../etc/passwd.txt', 'passwd.txt'), ('..\\..\\boot.ini.csv', 'boot.ini.csv'),
    ('my holes (2).TXT', 'my_holes_2_.txt'), ('.hidden.txt', 'hidden.txt')])
def test_upload_names_lose_folders_and_odd_characters(name, expected):
    assert sanitise_file_name(name) == expected


@pytest.mark.parametrize('name', ['run.sh', 'holes', '..', '/', '.txt', 'poses.txt/'])
def test_upload_names_without_a_poses_suffix_are_refused(name):
    with pytest.raises(UploadError, match='expected a name ending in'):
        sanitise_file_name(name)


def test_uploads_are_capped_and_text_only():
    assert check_upload(b'A 200 250 -27.75 0 0\n', 100).startswith('A 200')
    with pytest.raises(UploadError, match='limited to 10 bytes'):
        check_upload(b'x' * 11, 10)
    with pytest.raises(UploadError, match='binary'):
        check_upload((SAMPLES / 'bad' / 'binary.txt').read_bytes(), 1 << 20)
    with pytest.raises(UploadError, match='not UTF-8'):
        check_upload(b'A \xff 250\n', 100)


def test_program_folder_stores_uploads_under_safe_names_and_lists_only_its_programs(tmp_path):
    (tmp_path / 'programs').mkdir()
    (tmp_path / 'programs' / 'grid.txt').write_text('A 200 250 -27.75 0 0\n')
    (tmp_path / 'programs' / 'notes.md').write_text('not a program')
    folder = ProgramFolder(tmp_path / 'programs', tmp_path / 'uploads', 1000)
    assert folder.store('../../evil.txt', b'A 200 250 -27.75 0 0\n') == 'uploads/evil.txt'
    assert (tmp_path / 'uploads' / 'evil.txt').is_file() and not (tmp_path.parent / 'evil.txt').exists()
    assert folder.names() == ['grid.txt', 'uploads/evil.txt']
    with pytest.raises(UploadError, match='no program'):
        folder.path('../programs/grid.txt')
    with pytest.raises(UploadError, match='limited to 1000 bytes'):
        folder.store('big.txt', b'#' * 1001)


def test_preview_refuses_what_acme_drill_refuses_naming_line_and_field():
    settings, limits = SequencerSettings(), MachineLimits()
    bad = preview_job((SAMPLES / 'bad' / 'not_a_number.txt').read_bytes(), 'not_a_number.txt', settings, limits, 'j')
    assert not bad.ok and (bad.errors[0]['line'], bad.errors[0]['field']) == (2, 'Y')
    unreachable = preview_job((SAMPLES / 'bad' / 'unreachable.txt').read_bytes(), 'unreachable.txt', settings, limits,
                              'j')
    assert not unreachable.ok and len(unreachable.errors) == 1
    assert (unreachable.errors[0]['line'], unreachable.errors[0]['field']) == (3, 'X Y Z A B')
    assert 'hole \'B\'' in unreachable.errors[0]['message']
    grid = (SAMPLES / 'grid_5x10.txt').read_bytes()
    good = preview_job(grid, 'grid_5x10.txt', settings, limits, 'j')
    assert good.ok and len(good.holes) == 50 and sorted(good.order) == list(range(50))
    assert good.estimate_s > 0 and good.holes[0]['id'] == 'R1C01' and good.holes[0]['x_mm'] == pytest.approx(181.9)
    too_long = preview_job(grid, 'grid_5x10.txt', settings, limits, 'j', JobRequest(drill_time_s=40.0))
    assert not too_long.ok and too_long.errors[0]['field'].startswith('drill_time')


def test_error_location_reads_the_poses_file_messages():
    assert error_location('f.txt:12: field B: expected a number') == (12, 'B')
    assert error_location('f.txt:4: expected 5 fields') == (4, None)
    assert error_location('f.txt: no poses') == (None, None)
