"""Rigid-body inverse dynamics of ACME by recursive Newton-Euler (thesis Eq. 4.32-4.39).

The recursion is Craig's for the modified DH chain of Table 4-1 (links 1..5: frame, Y carriage,
X carriage, B rotation, A rotation with the drill, Table 4-2), joints J1 Z (d1), J2 Y (d2), J3 X
(d3) prismatic and J4 (theta4), J5 (theta5) revolute. Outward: velocities and accelerations, with
gravity entered as an upward acceleration of the base. Inward: forces and moments, and the joint
force or torque is their component along each joint axis. Eq. 4.33 as printed drops the Coriolis
term 2 w x (d' z) of prismatic joints; it is zero here (no rotation before the prismatic joints)
and kept for correctness.

The joint trajectory is given in the project's joint vector q = (d1, LA, LB, theta4, theta5); the
CoreXY forces follow by virtual work: F_A = (F_X - F_Y) / 2, F_B = (F_X + F_Y) / 2.
"""
from dataclasses import dataclass
import math

import numpy as np

import acme_kinematics as ak
from acme_description.bodies import link_frames, place_bodies

from .params import BODY_NAMES, StructureParams

__all__ = ['JointEfforts', 'LimitCheck', 'inverse_dynamics', 'minimum_jerk', 'XY_FORCE_LIMIT_N',
           'TILT_TORQUE_LIMIT_N_M', 'GRAVITY_TOWARDS_PANEL_M_S2']

#: Table 3-4: X-Y axes maximum force (combined) and A-B axes maximum torque.
XY_FORCE_LIMIT_N = 250.0
TILT_TORQUE_LIMIT_N_M = 58.0
#: Gravity in {0} for a horizontal panel below ACME (z of {0} points away from the panel), m/s^2.
GRAVITY_TOWARDS_PANEL_M_S2 = (0.0, 0.0, -9.81)

_PRISMATIC = (True, True, True, False, False)


@dataclass(frozen=True)
class LimitCheck:
    """Peak combined X-Y force (N) and tilt torque (N m) of a trajectory against Table 3-4."""

    xy_peak_n: float
    tilt_peak_n_m: float
    xy_limit_n: float
    tilt_limit_n_m: float

    @property
    def within_limits(self):
        return self.xy_peak_n <= self.xy_limit_n and self.tilt_peak_n_m <= self.tilt_limit_n_m

    def __str__(self):
        return (f'X-Y combined force peak {self.xy_peak_n:.2f} N of {self.xy_limit_n:.0f} N, '
                f'tilt torque peak {self.tilt_peak_n_m:.3f} N m of {self.tilt_limit_n_m:.0f} N m: '
                f'{"within" if self.within_limits else "BEYOND"} the limits')


@dataclass(frozen=True)
class JointEfforts:
    """Actuator efforts along a trajectory, arrays of shape (N,).

    Attributes
    ----------
    z_force_n, y_force_n, x_force_n : ndarray
        Forces of the Z stroke (all four actuators together), Y and X carriage joints, N.
    tilt_b_torque_n_m, tilt_a_torque_n_m : ndarray
        Torques of the tilt B (theta4) and A (theta5) joints, N m.
    """

    z_force_n: np.ndarray
    y_force_n: np.ndarray
    x_force_n: np.ndarray
    tilt_b_torque_n_m: np.ndarray
    tilt_a_torque_n_m: np.ndarray

    @property
    def motor_a_force_n(self):
        """CoreXY motor A belt force, N."""
        return (self.x_force_n - self.y_force_n) / 2.0

    @property
    def motor_b_force_n(self):
        """CoreXY motor B belt force, N."""
        return (self.x_force_n + self.y_force_n) / 2.0

    @property
    def xy_combined_n(self):
        """Resultant of the X and Y carriage forces, N (Table 3-4's "combined")."""
        return np.hypot(self.x_force_n, self.y_force_n)

    @property
    def tilt_combined_n_m(self):
        """Resultant of the two tilt torques, N m."""
        return np.hypot(self.tilt_b_torque_n_m, self.tilt_a_torque_n_m)

    def check_limits(self, xy_limit_n=XY_FORCE_LIMIT_N, tilt_limit_n_m=TILT_TORQUE_LIMIT_N_M):
        """Peak efforts against the Table 3-4 limits."""
        return LimitCheck(float(np.max(self.xy_combined_n)), float(np.max(self.tilt_combined_n_m)),
                          xy_limit_n, tilt_limit_n_m)


def _cross(a, b):
    """3-vector cross product (np.cross costs ~20x more for single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _dh_coordinates(q):
    """(N, 5) DH joint coordinates (d1, d2 = Y, d3 = X, theta4, theta5) from q = (d1, LA, LB, theta4, theta5)."""
    x, y = ak.motors_to_xy(q[:, 1], q[:, 2])
    return np.column_stack([q[:, 0], y, x, q[:, 3], q[:, 4]])


def _as_trajectory(name, value, n=None):
    value = np.asarray(value, dtype=float)
    value = value[None] if value.shape == (5,) else value
    if value.ndim != 2 or value.shape[1] != 5 or (n is not None and len(value) != n) or not np.all(np.isfinite(value)):
        expected = f'({n}, 5)' if n is not None else '(N, 5) or (5,)'
        raise ValueError(f'{name} of finite values with shape {expected} expected, got shape {value.shape}')
    return value


def inverse_dynamics(q, qd, qdd, params=None, gravity_m_s2=GRAVITY_TOWARDS_PANEL_M_S2, nose_force_n=None,
                     geometry=ak.Geometry()):
    """Joint forces and torques that drive the rigid ACME along a trajectory.

    Parameters
    ----------
    q, qd, qdd : array_like, shape (N, 5) or (5,)
        Joint positions (m, rad), velocities (m/s, rad/s) and accelerations (m/s^2, rad/s^2) in the
        project's order (d1, LA, LB, theta4, theta5).
    params : StructureParams, optional
        Bodies of Table 4-2 (default: the thesis' values).
    gravity_m_s2 : array_like, shape (3,)
        Gravity in {0}, m/s^2; default a horizontal panel below ACME.
    nose_force_n : array_like, shape (N, 3) or (3,), optional
        Force the panel or the process applies to the nose, in {0}, N.
    geometry : acme_kinematics.Geometry
        Kinematic model and lengths (default: Table 4-1); the tilt A torque is about its A axis.

    Returns
    -------
    JointEfforts
    """
    q = _as_trajectory('q', q)
    qd = _as_trajectory('qd', qd, len(q))
    qdd = _as_trajectory('qdd', qdd, len(q))
    gravity = np.asarray(gravity_m_s2, dtype=float)
    if gravity.shape != (3,):
        raise ValueError(f'gravity_m_s2 of shape (3,) expected, got {gravity.shape}')
    external = np.zeros((len(q), 3)) if nose_force_n is None else np.broadcast_to(
        np.asarray(nose_force_n, dtype=float), (len(q), 3))
    params = params or StructureParams()
    s, sd, sdd = _dh_coordinates(q), _dh_coordinates(qd), _dh_coordinates(qdd)
    efforts = np.empty((len(q), 5))
    z = np.array([0.0, 0.0, 1.0])
    for k in range(len(q)):
        frames = link_frames(q[k], geometry)
        bodies = place_bodies(q[k], params, geometry)
        # Link i's frame, its parent's, and the body data in link coordinates.
        R = [np.eye(3)] + [frames[i, :3, :3] for i in range(5)]
        o = [np.zeros(3)] + [frames[i, :3, 3] for i in range(5)]
        w, wd, vd = np.zeros(3), np.zeros(3), -gravity.copy()
        forces, moments, com_local = [], [], []
        for i in range(5):
            R_rel = R[i].T @ R[i + 1]                 # i_R_{i+1}
            P = R[i].T @ (o[i + 1] - o[i])            # i_P_{i+1}
            Rt = R_rel.T
            vd_next = Rt @ (_cross(wd, P) + _cross(w, _cross(w, P)) + vd)
            if _PRISMATIC[i]:
                w_next, wd_next = Rt @ w, Rt @ wd
                vd_next = vd_next + 2.0 * _cross(w_next, sd[k, i] * z) + sdd[k, i] * z
            else:
                w_next = Rt @ w + sd[k, i] * z
                wd_next = Rt @ wd + _cross(Rt @ w, sd[k, i] * z) + sdd[k, i] * z
            w, wd, vd = w_next, wd_next, vd_next
            body = bodies[BODY_NAMES[i]]
            pc = R[i + 1].T @ (body.com_m - o[i + 1])
            inertia = R[i + 1].T @ body.inertia_kg_m2 @ R[i + 1]
            vdc = _cross(wd, pc) + _cross(w, _cross(w, pc)) + vd
            forces.append(body.mass_kg * vdc)
            moments.append(inertia @ wd + _cross(w, inertia @ w))
            com_local.append(pc)
        # Inward, starting from the reaction the nose exerts on the environment.
        f = -(R[5].T @ external[k])
        n = np.zeros(3)
        P_next = np.zeros(3)
        R_next = np.eye(3)
        for i in reversed(range(5)):
            f_child = R_next @ f
            n = moments[i] + R_next @ n + _cross(com_local[i], forces[i]) + _cross(P_next, f_child)
            f = f_child + forces[i]
            efforts[k, i] = f[2] if _PRISMATIC[i] else n[2]
            R_next = R[i].T @ R[i + 1]
            P_next = R[i].T @ (o[i + 1] - o[i])
    return JointEfforts(efforts[:, 0], efforts[:, 1], efforts[:, 2], efforts[:, 3], efforts[:, 4])


def minimum_jerk(q_start, q_end, duration_s, dt_s):
    """Minimum-jerk (quintic, rest to rest) joint trajectory.

    Parameters
    ----------
    q_start, q_end : array_like, shape (5,)
        Joint vectors (m, rad).
    duration_s, dt_s : float
        Move duration and sample period, s.

    Returns
    -------
    t, q, qd, qdd : ndarray
        Times (N,) in s and joint positions, velocities, accelerations (N, 5).
    """
    if not (math.isfinite(duration_s) and duration_s > 0.0 and math.isfinite(dt_s) and 0.0 < dt_s <= duration_s):
        raise ValueError(f'0 < dt_s <= duration_s expected, got dt_s={dt_s}, duration_s={duration_s}')
    q_start, q_end = _as_trajectory('q_start', q_start)[0], _as_trajectory('q_end', q_end)[0]
    t = np.arange(0.0, duration_s + 0.5 * dt_s, dt_s)
    tau = np.clip(t / duration_s, 0.0, 1.0)[:, None]
    delta = q_end - q_start
    q = q_start + delta * (10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5)
    qd = delta * (30 * tau ** 2 - 60 * tau ** 3 + 30 * tau ** 4) / duration_s
    qdd = delta * (60 * tau - 180 * tau ** 2 + 120 * tau ** 3) / duration_s ** 2
    return t, q, qd, qdd
