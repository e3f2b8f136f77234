"""Poses files: the hole list a process engineer writes, parsed strictly and converted once to SI.

Two forms, both in millimetres and degrees (the only human-facing units of the project):

* text (the thesis' format), one pose per line, ``#`` starts a comment::

      # id   X      Y      Z      A    B      (mm, deg; TCP in the ACME base frame {0})
      H1     181.9  235.47 -11.75 0.0  0.0

  The id is optional, but either every line has one or none does; without ids a hole is named
  ``L<line number>``.
* CSV with a header naming the columns ``id`` (optional), ``x_mm``, ``y_mm``, ``z_mm``, ``a_deg``,
  ``b_deg`` in any order; ``#`` lines are comments.

Files from CAD/CAM exports: a UTF-8 byte-order mark and CRLF line ends are accepted; numerals a
person would not write although Python reads them (``2_50.0``, non-ASCII digits), a decimal comma,
a semicolon-delimited CSV and a UTF-16 file are each refused with a message naming exactly that.

X, Y, Z are the TCP position in {0} with Z where the nose meets the panel; A is the roll
(tilt A, theta5) and B the pitch (tilt B, theta4). Every defect raises :class:`PosesFileError`
naming the file, the line and the field; a value far outside the machine's workspace is taken for
a unit mistake (metres or inches for millimetres, radians for degrees...) and refused here, while a
pose just outside the limits is left to the inverse kinematics check, which names the limit.
"""
import csv
import hashlib
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import acme_kinematics as ak

__all__ = ['HolePose', 'hole_message', 'PosesFileError', 'WorkspaceBox', 'format_number', 'load_poses', 'parse_poses',
           'program_hash', 'write_poses_text']

MM_TO_M = 1e-3
#: How far outside the workspace a coordinate may lie before it is called a unit mistake.
UNIT_MISTAKE_MARGIN_M = 0.050
#: Tilts beyond this are certainly not a +-10 deg pose written in degrees.
UNIT_MISTAKE_TILT_DEG = 45.0
MAX_FILE_BYTES = 16 * 1024 * 1024

_CSV_COLUMNS = ('x_mm', 'y_mm', 'z_mm', 'a_deg', 'b_deg')
_TEXT_FIELDS = ('X', 'Y', 'Z', 'A', 'B')
_ID_PATTERN = re.compile(r'^[A-Za-z0-9_.:\-]{1,64}$')
#: A numeral as a person writes it: ASCII digits, one decimal point, an optional exponent.
_NUMERAL = re.compile(r'^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$', re.ASCII)
_NON_FINITE = re.compile(r'^[+-]?(nan|inf|infinity)$', re.IGNORECASE)
_DECIMAL_COMMA = re.compile(r'^[+-]?\d+,\d+$', re.ASCII)


class PosesFileError(ValueError):
    """A poses file that cannot be used; the message names the file, line and field."""


@dataclass(frozen=True)
class HolePose:
    """One hole: id, TCP position in {0} (m, nose on the panel) and the two tilts (rad).

    ``source`` is ``file:line`` for messages; ``normal`` the unit surface normal in {0} where the
    program gives one (CAD hole lists, :mod:`acme_sequencer.cad`), else None.
    """

    hole_id: str
    position_m: tuple
    tilt_a_rad: float
    tilt_b_rad: float
    source: str = ''
    normal: tuple = None

    def transform(self, geometry=ak.Geometry()):
        """TCP pose as a (4, 4) homogeneous matrix in m (the tilts as the kinematic model ``geometry`` reads them)."""
        return ak.tcp_transform(np.asarray(self.position_m), self.tilt_a_rad, self.tilt_b_rad, geometry)


def hole_message(hole, geometry):
    """The ``acme_msgs/Hole`` of a HolePose, its pose through the kinematic model ``geometry``."""
    from acme_common.conversions import matrix_to_pose
    from acme_msgs.msg import Hole

    message = Hole(id=hole.hole_id, pose=matrix_to_pose(hole.transform(geometry)), source=hole.source)
    if hole.normal is not None:
        message.normal.x, message.normal.y, message.normal.z = (float(v) for v in hole.normal)
    return message


@dataclass(frozen=True)
class WorkspaceBox:
    """Axis-aligned box of TCP positions (m) the joint limits allow, for the unit-mistake check."""

    low_m: tuple
    high_m: tuple

    @classmethod
    def from_limits(cls, limits=ak.JointLimits(), geometry=ak.Geometry()):
        """Box from joint limits: the TCP position is the carriage travel plus a constant (Eq. 4.13)."""
        low, high = limits.bounds()
        offset = geometry.tcp_offset_m
        # bounds() orders (d1, X, Y); the TCP axes are (X, Y, Z=d1).
        return cls(tuple(float(v) for v in low[[1, 2, 0]] + offset), tuple(float(v) for v in high[[1, 2, 0]] + offset))


def format_number(value, decimals=2):
    """``value`` with ``decimals`` places, never ``-0.00`` (a rounded negative zero prints as 0)."""
    return f'{round(float(value), decimals) + 0.0:.{decimals}f}'


def program_hash(data):
    """SHA-256 (hex) of a program's content (bytes), for the job's journal and the run report."""
    return hashlib.sha256(data).hexdigest()


def load_poses(path, workspace=None):
    """Read a poses file (text or CSV, chosen by a ``.csv`` suffix or a comma in the first data line).

    Parameters
    ----------
    path : str or Path
    workspace : WorkspaceBox, optional
        Defaults to the box of the default joint limits.

    Returns
    -------
    list of HolePose, in file order, SI units.

    Raises
    ------
    PosesFileError
        Missing, binary, empty or malformed file, duplicate ids, unit mistakes.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise PosesFileError(f'{path}: cannot read the poses file ({error.strerror})') from error
    return parse_poses(data, str(path), workspace, csv_form=path.suffix.lower() == '.csv' or None)


def parse_poses(data, name='<poses>', workspace=None, csv_form=None):
    """Parse poses file content (bytes or str); ``csv_form`` None detects the form. See :func:`load_poses`."""
    workspace = workspace or WorkspaceBox.from_limits()
    text = _decode(data, name)
    lines = text.splitlines()
    data_lines = [(number, line) for number, line in enumerate(lines, 1) if _strip_comment(line)]
    if not data_lines:
        raise PosesFileError(f'{name}: no poses (the file is empty or holds only comments)')
    first_number, first_line = data_lines[0]
    _refuse_semicolon_csv(name, first_number, first_line)
    if csv_form is None:
        csv_form = ',' in first_line and not _decimal_comma_line(first_line)
    rows = _csv_rows(data_lines, name) if csv_form else _text_rows(data_lines, name)
    holes = []
    seen = {}
    for number, hole_id, values in rows:
        where = f'{name}:{number}'
        if hole_id in seen:
            raise PosesFileError(f'{where}: field id: duplicate hole id {hole_id!r} (first on line {seen[hole_id]})')
        seen[hole_id] = number
        holes.append(_hole(where, hole_id, values, workspace))
    return holes


def write_poses_text(holes, path, header=''):
    """Write holes in the text form (mm, deg), e.g. to generate a grid; round-trips through :func:`load_poses`."""
    out = [f'# {line}' for line in header.splitlines()]
    out.append('# id X_mm Y_mm Z_mm A_deg B_deg')
    for hole in holes:
        values = [v / MM_TO_M for v in hole.position_m] + [math.degrees(hole.tilt_a_rad), math.degrees(hole.tilt_b_rad)]
        out.append(' '.join([hole.hole_id] + [format_number(v, 3) for v in values]))
    Path(path).write_text('\n'.join(out) + '\n', encoding='utf-8')


def _decode(data, name):
    if isinstance(data, str):
        return data
    if len(data) > MAX_FILE_BYTES:
        raise PosesFileError(f'{name}: {len(data)} bytes, expected a poses file below {MAX_FILE_BYTES} bytes')
    if data[:2] in (b'\xff\xfe', b'\xfe\xff') or _looks_utf16(data):
        raise PosesFileError(f'{name}: UTF-16 encoded text (as some CAD exports write it), expected UTF-8: '
                             f'save or export the file as UTF-8')
    nul = data.find(b'\x00')
    if nul >= 0:
        raise PosesFileError(f'{name}: binary file (NUL byte at offset {nul}), expected a text poses file')
    try:
        return data.decode('utf-8-sig')
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b'\n') + 1
        raise PosesFileError(f'{name}:{line}: binary or non-UTF-8 content (byte 0x{data[error.start]:02x} at offset '
                             f'{error.start}), expected a UTF-8 text poses file') from error


def _looks_utf16(data):
    """Text in UTF-16 without a byte-order mark: every other byte of the start is NUL."""
    head = data[:64]
    return len(head) >= 4 and (head[1::2].count(0) >= len(head) // 2 - 1 or head[0::2].count(0) >= len(head) // 2 - 1)


def _strip_comment(line):
    return line.split('#', 1)[0].strip()


def _refuse_semicolon_csv(name, number, line):
    cells = [cell.strip().lower() for cell in _strip_comment(line).split(';')]
    if len(cells) >= 5 and (set(_CSV_COLUMNS) <= set(cells) or ',' not in line or _decimal_comma_line(line, ';')):
        raise PosesFileError(f'{name}:{number}: semicolon-delimited CSV (a spreadsheet with a decimal-comma locale), '
                             f'expected commas between the columns and decimal points in the numbers: export '
                             f'as CSV with "," as the delimiter')


def _decimal_comma_line(line, separator=None):
    """True for a data line whose numbers are written with a decimal comma (``181,9 235,47 ...``)."""
    fields = _strip_comment(line).split(separator)
    return any(_DECIMAL_COMMA.match(field.strip()) for field in fields)


def _text_rows(data_lines, name):
    with_id = None
    for number, line in data_lines:
        fields = _strip_comment(line).split()
        if len(fields) not in (5, 6):
            hint = ''
            if len(fields) > 6 and all(_NUMERAL.match(f) for f in fields[-5:]):
                hint = (f' (is {" ".join(fields[:-5])!r} one hole id with spaces? ids have no spaces: write '
                        f'{"_".join(fields[:-5])!r})')
            raise PosesFileError(f'{name}:{number}: expected 5 fields (X Y Z A B) or 6 (id X Y Z A B), '
                                 f'got {len(fields)}: {line.strip()!r}{hint}')
        if with_id is None:
            with_id = len(fields) == 6
            first_line = number
        elif with_id != (len(fields) == 6):
            raise PosesFileError(f'{name}:{number}: expected {6 if with_id else 5} fields like line {first_line} '
                                 f'({"with" if with_id else "without"} a hole id), got {len(fields)}')
        hole_id = _check_id(fields[0], f'{name}:{number}') if with_id else f'L{number}'
        yield number, hole_id, list(zip(_TEXT_FIELDS, fields[-5:]))


def _csv_rows(data_lines, name):
    header_number, header_line = data_lines[0]
    header = [column.strip().lower() for column in next(csv.reader([header_line]))]
    expected = set(_CSV_COLUMNS)
    if not expected <= set(header) or not set(header) <= expected | {'id'} or len(set(header)) != len(header):
        raise PosesFileError(f'{name}:{header_number}: CSV header: expected the columns [id,] '
                             f'{",".join(_CSV_COLUMNS)} (any order), got {",".join(header)}')
    for number, line in data_lines[1:]:
        cells = next(csv.reader(io.StringIO(_strip_comment(line))))
        if len(cells) != len(header):
            raise PosesFileError(f'{name}:{number}: expected {len(header)} columns ({",".join(header)}), '
                                 f'got {len(cells)}')
        row = dict(zip(header, (cell.strip() for cell in cells)))
        hole_id = _check_id(row['id'], f'{name}:{number}') if 'id' in row else f'L{number}'
        yield number, hole_id, [(column, row[column]) for column in _CSV_COLUMNS]
    if len(data_lines) == 1:
        raise PosesFileError(f'{name}: no poses (a CSV header on line {header_number} and no rows)')


def _check_id(hole_id, where):
    if not _ID_PATTERN.match(hole_id):
        hint = f' (no spaces: write {"_".join(hole_id.split())!r})' if ' ' in hole_id.strip() else ''
        raise PosesFileError(f'{where}: field id: expected 1-64 characters of letters, digits, _ . : -, '
                             f'got {hole_id!r}{hint}')
    return hole_id


def _number(where, field_name, text):
    """A numeral as a person writes it; ``float`` alone would also take ``2_50.0`` or non-ASCII digits."""
    if _NUMERAL.match(text):
        value = float(text)
        if math.isfinite(value):
            return value
    if _NON_FINITE.match(text) or _NUMERAL.match(text):
        raise PosesFileError(f'{where}: field {field_name}: expected a finite number, got {text!r}')
    if _DECIMAL_COMMA.match(text):
        raise PosesFileError(f'{where}: field {field_name}: decimal comma in {text!r}, expected a decimal point '
                             f'({text.replace(",", ".")}): export the file with "." as the decimal separator')
    if '_' in text and _NUMERAL.match(text.replace('_', '')):
        raise PosesFileError(f'{where}: field {field_name}: {text!r} has a "_" digit separator, which a person '
                             f'does not write in a coordinate (a typo?); expected plain digits')
    if any(not c.isascii() for c in text):
        odd = ', '.join(f'{c!r} (U+{ord(c):04X})' for c in text if not c.isascii())
        raise PosesFileError(f'{where}: field {field_name}: non-ASCII character(s) {odd} in {text!r}, expected the '
                             f'digits 0-9, "." and "-" only')
    raise PosesFileError(f'{where}: field {field_name}: expected a number, got {text!r}')


def _hole(where, hole_id, named_values, workspace):
    numbers = []
    for field_name, text in named_values:
        numbers.append(_number(where, field_name, text))
    x_mm, y_mm, z_mm, a_deg, b_deg = numbers
    position_m = (x_mm * MM_TO_M, y_mm * MM_TO_M, z_mm * MM_TO_M)
    for axis, (field_name, _), value_m, low, high in zip('XYZ', named_values, position_m,
                                                          workspace.low_m, workspace.high_m):
        if not low - UNIT_MISTAKE_MARGIN_M <= value_m <= high + UNIT_MISTAKE_MARGIN_M:
            raise PosesFileError(
                f'{where}: field {field_name}: {value_m / MM_TO_M + 0.0:g} mm is far outside the workspace '
                f'{axis} [{low / MM_TO_M:.2f}, {high / MM_TO_M:.2f}] mm: poses files are in millimetres in the '
                f'ACME base frame {{0}} (a unit mistake?)')
    for (field_name, _), value in zip(named_values[3:], (a_deg, b_deg)):
        if abs(value) > UNIT_MISTAKE_TILT_DEG:
            raise PosesFileError(f'{where}: field {field_name}: {value:g} deg is far outside the +-10 deg tilt '
                                 f'range: tilts are in degrees (a unit mistake?)')
    return HolePose(hole_id, position_m, math.radians(a_deg), math.radians(b_deg), where)
