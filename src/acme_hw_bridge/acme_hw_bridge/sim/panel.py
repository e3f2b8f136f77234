"""The simulated panel: a surface under ACME, and the contact of the nose with it (pure, SI units).

Surfaces are heights ``z = h(x, y)`` in the ACME base frame {0} (the panel lies below ACME, its
normal pointing up towards it), written in the panel's own frame: origin at the apex (x0, y0) in
{0}, where the nose meets the panel at ``apex_z_m``, turned by ``yaw_rad`` about z0.

``plane``     h = 0
``cylinder``  a barrel (a fuselage seen from outside) of radius R whose axis runs along the panel's x
              axis: h = sqrt(R^2 - v^2) - R; its normals lean across the axis (along y0 at yaw 0)
``sphere``    h = sqrt(R^2 - u^2 - v^2) - R
``saddle``    h = -u^2 / (2 R) + v^2 / (2 R2): convex along u, concave along v (normals lean both ways)
``grid``      points with normals (a CSV in the panel frame, metres): each point's tangent plane
              holds around it (the nearest point in x-y is used); :func:`write_point_normal_grid`
              makes one from points and normals in {0}, e.g. a CAD hole list placed on ACME

Contact (:func:`nose_contact`): the nose is a flat disc of radius ``nose_radius_m`` (thesis 3.3:
30 mm diameter) at the TCP, perpendicular to the tool axis. Pressed at a tilt error e against the
tangent plane under it, its rim meets the panel first, r sin e before the centre would, and the
contact pressure grows linearly with penetration over the part of the disc in contact (an elastic
foundation whose total stiffness is ``stiffness_n_per_m``). So at a tilt the force starts earlier and
grows softer (edge contact) until the whole face bears, after which it is the flat value
k x penetration. The reaction is along the surface normal; the through-hole load cell in the nose
measures its component along the tool axis, cos e of it. A flat nose on a plane gives today's
k (d1_contact - d1).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass

import numpy as np

__all__ = ['PANEL_SHAPES', 'PanelSurface', 'Contact', 'nose_contact', 'load_point_normal_grid',
           'write_point_normal_grid']

PANEL_SHAPES = ('plane', 'cylinder', 'sphere', 'saddle', 'grid')
_GRID_COLUMNS = ('x_m', 'y_m', 'z_m', 'nx', 'ny', 'nz')
# Quadrature across the nose face (chords of the disc) for the edge-contact force.
_FACE_S = (np.arange(64) + 0.5) / 64 * 2.0 - 1.0
_FACE_CHORD = 2.0 * np.sqrt(1.0 - _FACE_S ** 2)
_FACE_CHORD_SUM = _FACE_CHORD.sum()


def load_point_normal_grid(path):
    """(points (N, 3), unit normals (N, 3)) in m from a CSV with columns x_m,y_m,z_m,nx,ny,nz.

    Raises ValueError naming the file, line and column of a bad value.
    """
    points, normals = [], []
    with open(path, newline='') as handle:
        rows = csv.reader(line for line in handle if not line.lstrip().startswith('#'))
        header = next(rows, None)
        if header is None or [h.strip() for h in header] != list(_GRID_COLUMNS):
            raise ValueError(f'{path}: header {",".join(_GRID_COLUMNS)} expected, got {header!r}')
        for line, row in enumerate(rows, start=2):
            if len(row) != len(_GRID_COLUMNS):
                raise ValueError(f'{path}: line {line}: {len(_GRID_COLUMNS)} values expected, got {len(row)}')
            values = []
            for name, text in zip(_GRID_COLUMNS, row):
                try:
                    value = float(text)
                except ValueError:
                    raise ValueError(f'{path}: line {line}: {name}: a number expected, got {text.strip()!r}') from None
                if not math.isfinite(value):
                    raise ValueError(f'{path}: line {line}: {name}: a finite number expected, got {text.strip()!r}')
                values.append(value)
            normal = np.array(values[3:])
            if np.linalg.norm(normal) == 0.0 or normal[2] <= 0.0:
                raise ValueError(f'{path}: line {line}: nz: a normal pointing up towards ACME (nz > 0) expected, '
                                 f'got {tuple(values[3:])}')
            points.append(values[:3])
            normals.append(normal / np.linalg.norm(normal))
    if not points:
        raise ValueError(f'{path}: no grid points')
    return np.array(points), np.array(normals)


def write_point_normal_grid(path, points_m, normals, apex_xy_m, apex_z_m, yaw_rad=0.0, comment=''):
    """Write the ``grid`` panel through ``points_m`` (N, 3) with unit ``normals`` (N, 3), both in {0}.

    The file holds them in the panel frame of a panel placed at ``apex_xy_m``, ``apex_z_m``,
    ``yaw_rad`` (the ``panel_*`` settings it is to be used with), so that the sim's surface passes
    through each point, tangent to its plane there; :func:`load_point_normal_grid` reads it back.
    Raises ValueError for a normal that does not point up towards ACME (the sim's panel lies below).
    """
    points, normals = np.atleast_2d(np.asarray(points_m, float)), np.atleast_2d(np.asarray(normals, float))
    if points.shape != normals.shape or points.shape[1:] != (3,) or not len(points):
        raise ValueError(f'points and normals of shape (N, 3) expected, got {points.shape} and {normals.shape}')
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    to_panel = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    local = (points - (apex_xy_m[0], apex_xy_m[1], apex_z_m)) @ to_panel.T
    local_normals = normals @ to_panel.T
    for index, normal in enumerate(local_normals):
        if not normal[2] > 0.0:
            raise ValueError(f'point {index}: a normal pointing up towards ACME (nz > 0) expected, got {tuple(normal)}')
    lines = [f'# {line}' for line in comment.splitlines()] + [','.join(_GRID_COLUMNS)]
    lines += [','.join(repr(float(v)) for v in (*p, *n)) for p, n in zip(local, local_normals)]
    with open(path, 'w') as handle:
        handle.write('\n'.join(lines) + '\n')


@dataclass(frozen=True)
class PanelSurface:
    """A panel surface placed in {0}; see the module docstring for the shapes.

    Attributes
    ----------
    shape : str
        One of :data:`PANEL_SHAPES`.
    apex_xy_m : tuple of 2 float
        Panel origin (the apex of a curved shape) in {0}, m.
    apex_z_m : float
        Height of the surface at the apex in {0}, m.
    yaw_rad : float
        Rotation of the panel frame about z0 (the cylinder's axis along x0 at 0).
    radius_m, second_radius_m : float
        Radius of the cylinder or sphere, or the saddle's convex radius; the saddle's concave radius.
    grid_points_m, grid_normals : ndarray (N, 3) or None
        The ``grid`` shape's points and unit normals in the panel frame.
    """

    shape: str = 'plane'
    apex_xy_m: tuple = (0.2944, 0.28547)
    apex_z_m: float = -0.02775
    yaw_rad: float = 0.0
    radius_m: float = 1.0
    second_radius_m: float = 1.0
    grid_points_m: np.ndarray | None = None
    grid_normals: np.ndarray | None = None

    def __post_init__(self):
        if self.shape not in PANEL_SHAPES:
            raise ValueError(f'panel_shape: expected one of {PANEL_SHAPES}, got {self.shape!r}')
        for name in ('radius_m', 'second_radius_m'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f'panel_{name}: expected a finite value > 0, got {value!r}')
        if self.shape == 'grid' and (self.grid_points_m is None or self.grid_normals is None):
            raise ValueError('panel_grid_file: the grid shape needs a point-normal grid file')

    def height_and_normal(self, x_m, y_m):
        """Surface height (m) and unit normal (a 3-tuple) in {0} at the point of {0} with these x, y.

        Raises ValueError when (x, y) is off the surface (beyond a cylinder's or sphere's radius).
        Plain floats: the sim asks this at every physics step.
        """
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        dx, dy = x_m - self.apex_xy_m[0], y_m - self.apex_xy_m[1]
        u, v = c * dx + s * dy, -s * dx + c * dy
        height, slope_u, slope_v = self._local(u, v)
        # Normal of z = h(u, v) is (-dh/du, -dh/dv, 1) in the panel frame; turn it back into {0}.
        nx, ny = -(c * slope_u - s * slope_v), -(s * slope_u + c * slope_v)
        length = math.sqrt(nx * nx + ny * ny + 1.0)
        return self.apex_z_m + height, (nx / length, ny / length, 1.0 / length)

    def _local(self, u, v):
        R, R2 = self.radius_m, self.second_radius_m
        if self.shape == 'plane':
            return 0.0, 0.0, 0.0
        if self.shape == 'saddle':
            return -u * u / (2 * R) + v * v / (2 * R2), -u / R, v / R2
        if self.shape == 'grid':
            return self._grid(u, v)
        across = v * v if self.shape == 'cylinder' else u * u + v * v
        if across >= R * R:
            raise ValueError(f'({u:.4f}, {v:.4f}) m in the panel frame is off the {self.shape} of radius {R} m')
        root = math.sqrt(R * R - across)
        slope_u = 0.0 if self.shape == 'cylinder' else -u / root
        return root - R, slope_u, -v / root

    def _grid(self, u, v):
        points, normals = self.grid_points_m, self.grid_normals
        nearest = int(np.argmin((points[:, 0] - u) ** 2 + (points[:, 1] - v) ** 2))
        (px, py, pz), (nx, ny, nz) = map(float, points[nearest]), map(float, normals[nearest])
        # Tangent plane of the nearest point: n . (p' - p) = 0.
        return pz - (nx * (u - px) + ny * (v - py)) / nz, -nx / nz, -ny / nz


@dataclass(frozen=True)
class Contact:
    """The nose against the panel: forces in N, the tilt error in rad, penetration in m."""

    normal_force_n: float        # reaction of the panel, along its normal
    axial_force_n: float         # what the load cell in the nose measures (along the tool axis)
    tilt_error_rad: float        # angle between the tool axis and the surface normal under the nose
    penetration_m: float         # of the nose centre below the tangent plane, along the normal


def nose_contact(surface, tcp_m, tool_axis, stiffness_n_per_m, nose_radius_m, under=None):
    """The contact of a flat nose of radius ``nose_radius_m`` at ``tcp_m`` with unit axis ``tool_axis``.

    The tangent plane at the surface point under the nose centre stands for the surface across the
    nose (its radius is small against the panel's curvature radii). ``under``: the (height, normal)
    of that point when the caller already knows it (the nose only moved along z0).
    """
    height, normal = under or surface.height_and_normal(tcp_m[0], tcp_m[1])
    cos_error = min(1.0, max(-1.0, sum(a * n for a, n in zip(tool_axis, normal))))
    error = math.acos(cos_error)
    centre = (height - tcp_m[2]) * normal[2]         # depth of the nose centre below the tangent plane
    rim = nose_radius_m * math.sin(error)             # the lowest rim point is this much deeper
    if centre >= rim:                                 # the whole face bears
        force = stiffness_n_per_m * centre
    elif centre <= -rim:                              # not touching
        force = 0.0
    else:                                             # edge contact: integrate over the disc's chords
        depth = np.maximum(centre + rim * _FACE_S, 0.0)
        force = stiffness_n_per_m * float(depth @ _FACE_CHORD) / _FACE_CHORD_SUM
    return Contact(force, force * cos_error, error, centre)
