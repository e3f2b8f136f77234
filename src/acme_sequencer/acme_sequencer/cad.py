"""Hole lists from CAD: points and surface normals in the part's frame, placed on ACME, made drilling poses.

Two files, both human-facing (millimetres, degrees), parsed strictly; every defect raises
:class:`CadFileError` (a :class:`~acme_sequencer.poses.PosesFileError`) naming the file, line and field:

* the hole list, a CSV with a header naming ``x_mm, y_mm, z_mm, nx, ny, nz`` and optionally ``id``
  (any order; ``#`` lines are comments): hole points on the part's surface and the surface normals
  there, pointing out of the part (towards ACME), in the part's (CAD) frame;
* the placement of the part in ACME's base frame {0}, a YAML file with either the transform::

      translation_mm: [x, y, z]            # the part frame's origin in {0}
      rotation_rpy_deg: [roll, pitch, yaw] # fixed-axis x-y-z angles: R = Rz(yaw) Ry(pitch) Rx(roll)

  or three reference points known in both frames (e.g. tooling holes probed after placement)::

      reference_points:
        part_mm: [[x, y, z], [x, y, z], [x, y, z]]
        acme_mm: [[x, y, z], [x, y, z], [x, y, z]]

  from which the rigid transform is fitted (least squares); points in a line, or a fit whose
  residual passes ``max_residual_mm`` (default 0.5 mm: a point mixed up or mismeasured), are refused.

:func:`load_cad_holes` turns each point and normal into a drilling pose through the kinematic model
(``acme_kinematics.point_normal_reachability``): the tilts that put the tool axis along the normal
(Table 4-1 can follow the x-z part of a normal only; the gimbal follows it whole). The holes keep
their normal, so :func:`acme_sequencer.validation.validate_job` refuses a normal the model cannot
follow, or that needs a tilt beyond its limit, with the angle it lacks, and the run report gives the
normality error per hole.
"""
import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

import acme_kinematics as ak

from .poses import MM_TO_M, HolePose, PosesFileError, _check_id, _decode, _number, _strip_comment

__all__ = ['CadFileError', 'Placement', 'load_placement', 'placement_from_points', 'parse_cad_holes', 'load_cad_holes']

_COLUMNS = ('x_mm', 'y_mm', 'z_mm', 'nx', 'ny', 'nz')
#: Largest residual of a three-point placement fit before a point is taken for mixed up or mismeasured.
MAX_RESIDUAL_MM = 0.5


class CadFileError(PosesFileError):
    """A CAD hole list or placement that cannot be used; the message names the file, line and field."""


@dataclass(frozen=True)
class Placement:
    """The part's frame in {0}: ``p0 = rotation @ p_part + translation_m``; ``residual_m`` of a point fit."""

    rotation: np.ndarray
    translation_m: np.ndarray
    source: str = ''
    residual_m: float = 0.0

    def apply(self, points_m, normals):
        """Points (N, 3) in m and normals (N, 3) of the part frame, in {0}."""
        return points_m @ self.rotation.T + self.translation_m, normals @ self.rotation.T


def _rpy_matrix(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def placement_from_points(part_m, acme_m, source='reference_points', max_residual_mm=MAX_RESIDUAL_MM):
    """Rigid transform fitted to three (or more) points known in the part frame and in {0} (Kabsch).

    Raises CadFileError when the points are (nearly) in a line or the fit leaves a point more than
    ``max_residual_mm`` from where it was measured (naming the point).
    """
    part, acme = np.asarray(part_m, dtype=float), np.asarray(acme_m, dtype=float)
    part_centre, acme_centre = part.mean(axis=0), acme.mean(axis=0)
    a, b = part - part_centre, acme - acme_centre
    spread = np.linalg.svd(a, compute_uv=False)
    if spread[1] < 1e-3 * max(spread[0], 1e-9) or spread[1] < 1e-3:
        raise CadFileError(f'{source}: field part_mm: the reference points are (nearly) in a line, expected three '
                           f'points spread over the part (at least 1 mm off the line through the others)')
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    translation = acme_centre - rotation @ part_centre
    residuals = np.linalg.norm(part @ rotation.T + translation - acme, axis=1)
    worst = int(np.argmax(residuals))
    if residuals[worst] > max_residual_mm * MM_TO_M:
        raise CadFileError(f'{source}: field acme_mm: reference point {worst + 1} lies {residuals[worst] / MM_TO_M:.2f} mm '
                           f'from where the other points place it (at most {max_residual_mm:g} mm): are the points '
                           f'given in the same order in both frames, and in millimetres?')
    return Placement(rotation, translation, source, float(residuals.max()))


def _triple(value, where, name):
    if not (isinstance(value, (list, tuple)) and len(value) == 3):
        raise CadFileError(f'{where}: field {name}: expected a list of 3 numbers, got {value!r}')
    numbers = []
    for item in value:
        if isinstance(item, bool) or not isinstance(item, (int, float)) or not math.isfinite(item):
            raise CadFileError(f'{where}: field {name}: expected finite numbers, got {item!r}')
        numbers.append(float(item))
    return numbers


def load_placement(path, max_residual_mm=MAX_RESIDUAL_MM):
    """The placement of the part on ACME from a YAML file (see the module docstring)."""
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text(encoding='utf-8'))
    except OSError as error:
        raise CadFileError(f'{path}: cannot read the placement file ({error.strerror})') from error
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f'{path}:{mark.line + 1}' if mark else str(path)
        raise CadFileError(f'{where}: not valid YAML ({getattr(error, "problem", error)})') from error
    where = str(path)
    if not isinstance(document, dict):
        raise CadFileError(f'{where}: expected a mapping with translation_mm and rotation_rpy_deg, or reference_points')
    keys = set(document)
    if keys == {'translation_mm', 'rotation_rpy_deg'}:
        translation = np.array(_triple(document['translation_mm'], where, 'translation_mm')) * MM_TO_M
        roll, pitch, yaw = (math.radians(v) for v in _triple(document['rotation_rpy_deg'], where, 'rotation_rpy_deg'))
        return Placement(_rpy_matrix(roll, pitch, yaw), translation, where)
    if keys == {'reference_points'}:
        points = document['reference_points']
        if not isinstance(points, dict) or set(points) != {'part_mm', 'acme_mm'}:
            raise CadFileError(f'{where}: field reference_points: expected part_mm and acme_mm, got {points!r}')
        frames = {}
        for name in ('part_mm', 'acme_mm'):
            value = points[name]
            if not isinstance(value, list) or len(value) < 3:
                raise CadFileError(f'{where}: field reference_points.{name}: expected 3 points [x, y, z], got {value!r}')
            frames[name] = [_triple(p, where, f'reference_points.{name}[{i}]') for i, p in enumerate(value)]
        if len(frames['part_mm']) != len(frames['acme_mm']):
            raise CadFileError(f'{where}: field reference_points: {len(frames["part_mm"])} part points and '
                               f'{len(frames["acme_mm"])} ACME points, expected the same points in both frames')
        return placement_from_points(np.array(frames['part_mm']) * MM_TO_M, np.array(frames['acme_mm']) * MM_TO_M,
                                     f'{where} reference_points', max_residual_mm)
    raise CadFileError(f'{where}: expected the keys translation_mm and rotation_rpy_deg, or reference_points; '
                       f'got {sorted(keys)}')


def _rows(text, name):
    data_lines = [(number, line) for number, line in enumerate(text.splitlines(), 1) if _strip_comment(line)]
    if not data_lines:
        raise CadFileError(f'{name}: no holes (the file is empty or holds only comments)')
    header_number, header_line = data_lines[0]
    header = [column.strip().lower() for column in next(csv.reader([header_line]))]
    if not set(_COLUMNS) <= set(header) or not set(header) <= set(_COLUMNS) | {'id'} or len(set(header)) != len(header):
        raise CadFileError(f'{name}:{header_number}: CSV header: expected the columns [id,] {",".join(_COLUMNS)} '
                           f'(any order), got {",".join(header)}')
    if len(data_lines) == 1:
        raise CadFileError(f'{name}: no holes (a CSV header on line {header_number} and no rows)')
    seen = {}
    for number, line in data_lines[1:]:
        where = f'{name}:{number}'
        cells = next(csv.reader(io.StringIO(_strip_comment(line))))
        if len(cells) != len(header):
            raise CadFileError(f'{where}: expected {len(header)} columns ({",".join(header)}), got {len(cells)}')
        row = dict(zip(header, (cell.strip() for cell in cells)))
        hole_id = _check_id(row['id'], where) if 'id' in row else f'L{number}'
        if hole_id in seen:
            raise CadFileError(f'{where}: field id: duplicate hole id {hole_id!r} (first on line {seen[hole_id]})')
        seen[hole_id] = number
        try:
            values = [_number(where, column, row[column]) for column in _COLUMNS]
        except PosesFileError as error:
            raise CadFileError(str(error)) from None
        normal = np.array(values[3:])
        length = float(np.linalg.norm(normal))
        if length == 0.0:
            raise CadFileError(f'{where}: field nx ny nz: a zero normal, expected the surface normal at the hole')
        if abs(length - 1.0) > 0.01:
            raise CadFileError(f'{where}: field nx ny nz: normal of length {length:.4f}, expected a unit vector '
                               f'(within 1 %): a column mixed up, or a point given as a normal?')
        yield where, hole_id, np.array(values[:3]) * MM_TO_M, normal / length


def parse_cad_holes(data, placement, name='<cad holes>', geometry=ak.Geometry(), limits=ak.JointLimits()):
    """Drilling poses (HolePose, with ``normal`` in {0}) from CAD hole list content (bytes or str).

    The tilts put the tool axis along each normal as far as the kinematic model can (the validation
    then refuses what it cannot, with the angle). A normal pointing away from ACME after the placement
    (a flipped normal, or the part placed upside down) is refused here.
    """
    try:
        text = _decode(data, name)
    except PosesFileError as error:
        raise CadFileError(str(error)) from None
    rows = list(_rows(text, name))
    sources = [where for where, _, _, _ in rows]
    points, normals = placement.apply(np.array([r[2] for r in rows]), np.array([r[3] for r in rows]))
    for where, normal in zip(sources, normals):
        if normal[2] <= 0.0:
            raise CadFileError(f'{where}: field nx ny nz: the normal points {math.degrees(math.acos(normal[2])):.1f} '
                               f'deg from z0 after the placement ({placement.source}), away from ACME: normals point '
                               f'out of the part, towards ACME')
    T, _ = ak.point_normal_reachability(points, normals, limits=limits, geometry=geometry)
    q = ak.ipk_closed_form(T, geometry)
    return [HolePose(hole_id, tuple(float(v) for v in point), float(joints[4]), float(joints[3]), where,
                     tuple(float(v) for v in normal))
            for (where, hole_id, _, _), point, normal, joints in zip(rows, points, normals, q)]


def load_cad_holes(path, placement, geometry=ak.Geometry(), limits=ak.JointLimits()):
    """Read a CAD hole list (see :func:`parse_cad_holes`); ``placement`` a Placement or a placement file path."""
    path = Path(path)
    if not isinstance(placement, Placement):
        placement = load_placement(placement)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise CadFileError(f'{path}: cannot read the CAD hole list ({error.strerror})') from error
    return parse_cad_holes(data, placement, str(path), geometry, limits)
