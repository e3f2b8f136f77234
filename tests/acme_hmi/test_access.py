"""The panel's access rules, command log, upload checks and program folder (no ROS, no browser)."""
import json
from pathlib import Path

import pytest

from acme_hmi.access import AccessError, CommandLog, ControlDesk, UploadError, check_upload, sanitise_file_name
from acme_hmi.programs import ProgramFolder, error_location, preview_job
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import JobRequest, MachineLimits

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'


def test_one_client_in_control_others_read_only_and_stop_all_from_anyone():
    desk = ControlDesk('1234')
    desk.connect('a', 'tablet')
    desk.connect('b', 'pi')
    with pytest.raises(AccessError, match='take control first'):
        desk.check('a', 'start')
    desk.check('a', 'stop_all')                          # a stop is never locked out
    assert desk.take_control('a') is None
    desk.check('a', 'start')
    with pytest.raises(AccessError, match='tablet is in control'):
        desk.check('b', 'start')
    desk.check('b', 'stop_all')
    assert desk.take_control('b') == 'a'                 # the panel at the machine can always take over
    assert desk.view('a') == {'role': 'operator', 'in_control': False, 'controller': 'pi', 'clients': 2}
    desk.disconnect('b')                                 # the last connection of the holder hands control back
    assert desk.view('a')['controller'] is None


def test_jog_and_settings_need_the_engineer_pin():
    desk = ControlDesk('1234')
    desk.connect('a')
    desk.take_control('a')
    with pytest.raises(AccessError, match='engineer only'):
        desk.check('a', 'jog_start')
    with pytest.raises(AccessError, match='wrong engineer PIN'):
        desk.login('a', '0000')
    desk.login('a', '1234')
    desk.check('a', 'jog_start')
    desk.check('a', 'settings')
    desk.logout('a')
    with pytest.raises(AccessError):
        desk.check('a', 'settings')


def test_command_log_records_who_when_and_the_answer(tmp_path):
    log = CommandLog(tmp_path / 'log' / 'commands.jsonl', keep=2)
    log.record('pi', 'operator', 'start', True, 'job sent', {'panel_id': 'P1'})
    log.record('tablet', 'engineer', 'jog_start', False, 'engineer only')
    log.record('pi', 'operator', 'stop_all', True, 'stopped')
    lines = [json.loads(line) for line in (tmp_path / 'log' / 'commands.jsonl').read_text().splitlines()]
    assert [e['command'] for e in lines] == ['start', 'jog_start', 'stop_all']     # the file keeps all
    assert lines[0]['who'] == 'pi' and lines[0]['args'] == {'panel_id': 'P1'} and lines[0]['utc'].endswith('Z')
    assert [e['command'] for e in log.recent()] == ['stop_all', 'jog_start']      # memory keeps the last ones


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
