"""Poses files: both forms parse to SI, and every defect is refused naming the file, line and field."""
import math
from pathlib import Path

import pytest

from acme_sequencer.poses import HolePose, PosesFileError, format_number, load_poses, parse_poses, write_poses_text

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'


def test_sample_grid_is_the_thesis_5x10_grid_at_25_mm_pitch():
    holes = load_poses(SAMPLES / 'grid_5x10.txt')
    assert len(holes) == 50 and len({h.hole_id for h in holes}) == 50
    xs = sorted({round(h.position_m[0], 6) for h in holes})
    ys = sorted({round(h.position_m[1], 6) for h in holes})
    assert (len(xs), len(ys)) == (10, 5)
    assert all(math.isclose(b - a, 0.025, abs_tol=1e-9) for a, b in zip(xs, xs[1:]))
    assert all(math.isclose(b - a, 0.025, abs_tol=1e-9) for a, b in zip(ys, ys[1:]))


def test_text_form_converts_mm_and_deg_to_si_once():
    hole, = parse_poses('# comment\nH7  300.5 250 -11.75  2 -3  # trailing comment\n', 'f.txt')
    assert hole.hole_id == 'H7' and hole.source == 'f.txt:2'
    assert hole.position_m == pytest.approx((0.3005, 0.25, -0.01175))
    assert (hole.tilt_a_rad, hole.tilt_b_rad) == pytest.approx((math.radians(2), math.radians(-3)))


def test_lines_without_ids_are_named_by_line():
    holes = parse_poses('300 250 -11.75 0 0\n\n310 250 -11.75 0 0\n')
    assert [h.hole_id for h in holes] == ['L1', 'L3']


def test_csv_form_with_header_in_any_column_order():
    holes = load_poses(SAMPLES / 'tilted_panel.csv')
    assert [h.hole_id for h in holes] == ['S1', 'S2', 'S3', 'S4']
    hole, = parse_poses('b_deg,a_deg,z_mm,y_mm,x_mm\n1,2,-11.75,250,300\n', 'p.csv')
    assert hole.position_m == pytest.approx((0.3, 0.25, -0.01175))
    assert (hole.tilt_a_rad, hole.tilt_b_rad) == pytest.approx((math.radians(2), math.radians(1)))


def test_written_text_round_trips(tmp_path):
    holes = load_poses(SAMPLES / 'tilted_panel.csv')
    write_poses_text(holes, tmp_path / 'out.txt', header='round trip')
    again = load_poses(tmp_path / 'out.txt')
    assert [h.hole_id for h in again] == [h.hole_id for h in holes]
    for a, b in zip(again, holes):
        assert a.position_m == pytest.approx(b.position_m, abs=1e-6)
        assert a.tilt_a_rad == pytest.approx(b.tilt_a_rad, abs=1e-6)


@pytest.mark.parametrize('name, match', [
    ('wrong_columns.txt', r'wrong_columns\.txt:3: expected 6 fields like line 2 \(with a hole id\), got 5'),
    ('not_a_number.txt', r'not_a_number\.txt:2: field Y: expected a number, got \'two_fifty\''),
    ('nan.txt', r'nan\.txt:2: field Z: expected a finite number, got \'nan\''),
    ('infinite.txt', r'infinite\.txt:2: field A: expected a finite number, got \'inf\''),
    ('duplicate_id.txt', r'duplicate_id\.txt:2: field id: duplicate hole id \'A\' \(first on line 1\)'),
    ('empty.txt', r'empty\.txt: no poses \(the file is empty or holds only comments\)'),
    ('binary.txt', r'binary\.txt: binary file \(NUL byte at offset 8\)'),
    ('metres_not_mm.txt', r'metres_not_mm\.txt:1: field X: 0\.2 mm is far outside the workspace X '
                          r'\[160\.90, 427\.90\] mm.*unit mistake'),
])
def test_shipped_bad_files_are_refused_naming_file_line_and_field(name, match):
    with pytest.raises(PosesFileError, match=match):
        load_poses(SAMPLES / 'bad' / name)


@pytest.mark.parametrize('content, match', [
    (b'', r'no poses'),
    (b'\xff\xfe3\x00', r'p\.txt: UTF-16 encoded text .*expected UTF-8'),
    (b'A 300 250 -11.75 0 0\n\xe9t\xe9 300 250 -11 0 0\n', r'p\.txt:2: binary or non-UTF-8'),
    (b'A 300 250 -11.75 0 0\n300 250 -11.75 0 0\n',
     r'p\.txt:2: expected 6 fields like line 1 \(with a hole id\), got 5'),
    (b'A 300 250 -11.75 0 0 7\n', r'p\.txt:1: expected 5 fields .* got 7'),
    (b'A 300 250 -11.75 0 1e400\n', r'field B: expected a finite number'),
    (b'A 300 250 -11.75 0 90\n', r'field B: 90 deg is far outside the \+-10 deg tilt range'),
    (b'A 11.8 9.8 -0.46 0 0\n', r'field X: 11\.8 mm is far outside'),  # inches
    (b'A 300 250 -1175 0 0\n', r'field Z: -1175 mm is far outside the workspace Z'),
    (b'A/1 300 250 -11.75 0 0\n', r'field id: expected 1-64 characters'),
])
def test_bad_content_is_refused(content, match):
    with pytest.raises(PosesFileError, match=match):
        parse_poses(content, 'p.txt')


def test_values_just_outside_the_limits_are_left_to_the_ipk_check():
    # 30 deg and X 12 mm past the limit are not unit mistakes: the IPK check names the limit later.
    hole, = parse_poses('A 440 250 -11.75 0 30\n', 'p.txt')
    assert hole.tilt_b_rad == pytest.approx(math.radians(30)) and hole.position_m[0] == pytest.approx(0.44)


@pytest.mark.parametrize('content, match', [
    ('x_mm,y_mm,z_mm,a_deg\n300,250,-11.75,0\n', r'p\.csv:1: CSV header: expected the columns'),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg,z_mm\n', r'CSV header'),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg\n', r'p\.csv: no poses \(a CSV header on line 1 and no rows\)'),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg\nA,300,250,-11.75,0\n', r'p\.csv:2: expected 6 columns'),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg\nA,300,,-11.75,0,0\n', r'p\.csv:2: field y_mm: expected a number, got \'\''),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg\nA,300,250,-11.75,0,0\nA,310,250,-11.75,0,0\n', r'p\.csv:3: field id: duplicate'),
])
def test_bad_csv_is_refused(content, match):
    with pytest.raises(PosesFileError, match=match):
        parse_poses(content, 'p.csv', csv_form=True)


def test_missing_file_names_it(tmp_path):
    with pytest.raises(PosesFileError, match=r'nowhere\.txt: cannot read the poses file'):
        load_poses(tmp_path / 'nowhere.txt')


def test_cad_exports_with_a_byte_order_mark_and_crlf_are_accepted():
    text = '\ufeffid,x_mm,y_mm,z_mm,a_deg,b_deg\r\nH1,300,250,-27.75,0,0\r\nH2,310,250,-27.75,0,0\r\n'
    holes = parse_poses(text.encode('utf-8'), 'p.csv')
    assert [h.hole_id for h in holes] == ['H1', 'H2'] and holes[1].position_m[0] == pytest.approx(0.31)
    holes = parse_poses(b'\xef\xbb\xbfH1 300 250 -27.75 0 0\r\nH2 310 250 -27.75 0 0\r\n', 'p.txt')
    assert holes[1].source == 'p.txt:2'


@pytest.mark.parametrize('content, match', [
    ('H1 2_50.0 250 -27.75 0 0\n', r"p\.txt:1: field X: '2_50\.0' has a \"_\" digit separator"),
    ('H1 \uff13\uff10\uff10 250 -27.75 0 0\n', r"p\.txt:1: field X: non-ASCII character\(s\) '\uff13' \(U\+FF13\)"),
    ('H1 \u0663\u0660\u0660 250 -27.75 0 0\n', r'field X: non-ASCII character'),
    ('H1 300,5 250,25 -27,75 0 0\n', r"p\.txt:1: field X: decimal comma in '300,5', expected a decimal point \(300\.5\)"),
    ('H1 300 250,25 -27.75 0 0\n', r'field Y: decimal comma'),
    ('id;x_mm;y_mm;z_mm;a_deg;b_deg\nH1;300,5;250;-27,75;0;0\n', r'p\.txt:1: semicolon-delimited CSV'),
    ('H1;300,5;250;-27,75;0;0\n', r'semicolon-delimited CSV'),
    ('H 1 300 250 -27.75 0 0\n', r"got 7: .*is 'H 1' one hole id with spaces\? ids have no spaces: write 'H_1'"),
    ('id,x_mm,y_mm,z_mm,a_deg,b_deg\nH 1,300,250,-27.75,0,0\n', r"p\.txt:2: field id: .*got 'H 1' \(no spaces: write 'H_1'\)"),
])
def test_numerals_and_layouts_a_person_would_not_write_are_refused_saying_why(content, match):
    with pytest.raises(PosesFileError, match=match):
        parse_poses(content.encode('utf-8'), 'p.txt')


@pytest.mark.parametrize('encoding', ['utf-16', 'utf-16-le', 'utf-16-be'])
def test_a_utf16_file_is_named_as_such(encoding):
    with pytest.raises(PosesFileError, match=r'p\.txt: UTF-16 encoded text .*save or export the file as UTF-8'):
        parse_poses('H1 300 250 -27.75 0 0\n'.encode(encoding), 'p.txt')


def test_negative_zero_prints_as_zero(tmp_path):
    hole = HolePose('H1', (0.3, 0.25, -1e-7), -1e-9, 0.0)
    write_poses_text([hole], tmp_path / 'out.txt')
    assert (tmp_path / 'out.txt').read_text().splitlines()[-1] == 'H1 300.000 250.000 0.000 0.000 0.000'
    assert format_number(-0.004) == '0.00' and format_number(-0.006) == '-0.01'
