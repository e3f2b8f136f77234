"""Lumped flexible multi-body model of ACME clamped on a panel (thesis 4.4.1-4.4.2), linear.

Degrees of freedom (small motions about the clamped equilibrium, SI units):

- the frame as a rigid body on the four suction cups: translations x, y, z and rotations rx, ry, rz
  of the frame about the centre of the cups' plane (the cups are planar x-y + torsion + normal
  spring-dampers, Table 4-3, at the positions of :class:`StructureParams`);
- the Y carriage joint: the Y carriage, X carriage and both tilt bodies sliding along y on the
  clamped Y axis spring;
- the X carriage joint: the X carriage and both tilt bodies sliding along x on the clamped X axis
  spring. The tilt joints and the Z actuators are rigid (Table 4-3 gives them no compliance).

The carriages' pose follows the joint vector through the modified DH chain, so the inertia seen by
each spring changes over the workspace. Inputs are the nose force (Fx, Fy, Fz) in N applied at the
TCP; outputs the TCP's displacement (m), velocity (m/s) and acceleration (m/s^2) in {0}, nine in all.
Gravity only shifts the equilibrium of a linear model and is left out.
"""
import math

import numpy as np
import scipy.linalg
import scipy.signal
import control

import acme_kinematics as ak
from acme_description.bodies import as_joint_vector, link_frames, place_bodies

from .params import StructureParams

__all__ = ['StructuralModel', 'DOF_NAMES', 'OUTPUT_NAMES', 'INPUT_NAMES', 'AXES']

DOF_NAMES = ('frame_x', 'frame_y', 'frame_z', 'frame_rx', 'frame_ry', 'frame_rz', 'y_joint', 'x_joint')
INPUT_NAMES = ('Fx', 'Fy', 'Fz')
OUTPUT_NAMES = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'ax', 'ay', 'az')
AXES = ('x', 'y', 'z')

_Y_JOINT, _X_JOINT = 6, 7
#: Bodies moved by each carriage joint (the CoreXY gantry: Y carries X).
_CARRIED_BY_Y = ('y_carriage', 'x_carriage', 'b_rotation', 'a_rotation')
_CARRIED_BY_X = ('x_carriage', 'b_rotation', 'a_rotation')


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _axis_index(axis):
    if axis not in AXES:
        raise ValueError(f"axis 'x', 'y' or 'z' expected, got {axis!r}")
    return AXES.index(axis)


class StructuralModel:
    """ACME's structure at one pose, as mass, damping and stiffness matrices and a state space.

    Parameters
    ----------
    q : array_like, shape (5,), optional
        Joint vector (d1, LA, LB, theta4, theta5) in m and rad; None is ``acme_kinematics.HOME_Q``.
    extra_nose_mass_kg : float
        A point mass fixed at the nose (e.g. 1.5 kg for the voice coil actuator's casing).
    stiffness_scale, damping_scale : float
        Multipliers on every stiffness and every damping of ``params`` (sensitivity studies).
    params : StructureParams, optional
        Bodies and joints; None uses the thesis' Tables 4-2 and 4-3.
    geometry : acme_kinematics.Geometry, optional
        Kinematic model and lengths placing the bodies; None is Table 4-1
        (``acme_kinematics.load_config().geometry`` follows config/kinematics.yaml).

    Notes
    -----
    States are ``[u, du/dt]`` with ``u`` the eight :data:`DOF_NAMES` (m and rad).
    """

    def __init__(self, q=None, extra_nose_mass_kg=0.0, stiffness_scale=1.0, damping_scale=1.0, params=None,
                 geometry=None):
        if not (math.isfinite(extra_nose_mass_kg) and extra_nose_mass_kg >= 0.0):
            raise ValueError(f'extra_nose_mass_kg >= 0 expected, got {extra_nose_mass_kg}')
        self.q = as_joint_vector(q)
        self.geometry = geometry or ak.Geometry()
        self.extra_nose_mass_kg = float(extra_nose_mass_kg)
        self.params = (params or StructureParams()).scaled(stiffness_scale, damping_scale)
        cups = np.asarray(self.params.cup_positions_xy_m)
        self.reference_point_m = np.array([*cups.mean(axis=0), self.params.cup_plane_z_m])
        self.nose_m = link_frames(self.q, self.geometry)[4, :3, 3]
        self.nose_jacobian = self._point_jacobian(self.nose_m, ('y', 'x'))
        self.mass_matrix = self._mass_matrix()
        # Springs as rows of G (elongation = G u), their stiffness and damping, and named groups of rows.
        self._spring_rows, self._spring_stiffness, damping, self._spring_groups = self._springs()
        G = self._spring_rows
        self.stiffness_matrix = G.T @ np.diag(self._spring_stiffness) @ G
        self.damping_matrix = G.T @ np.diag(damping) @ G

    # -- matrices ---------------------------------------------------------------------------------
    def _point_jacobian(self, point_m, joints):
        """(3, 8) map from u to the small displacement of a point moved by the frame and ``joints``."""
        J = np.zeros((3, len(DOF_NAMES)))
        J[:, :3] = np.eye(3)
        J[:, 3:6] = -_skew(point_m - self.reference_point_m)
        if 'y' in joints:
            J[1, _Y_JOINT] = 1.0
        if 'x' in joints:
            J[0, _X_JOINT] = 1.0
        return J

    def _mass_matrix(self):
        n = len(DOF_NAMES)
        M = np.zeros((n, n))
        J_rot = np.zeros((3, n))
        J_rot[:, 3:6] = np.eye(3)
        for name, body in place_bodies(self.q, self.params, self.geometry).items():
            joints = tuple(j for j, carried in (('y', _CARRIED_BY_Y), ('x', _CARRIED_BY_X)) if name in carried)
            J = self._point_jacobian(body.com_m, joints)
            M += body.mass_kg * J.T @ J + J_rot.T @ body.inertia_kg_m2 @ J_rot
        M += self.extra_nose_mass_kg * self.nose_jacobian.T @ self.nose_jacobian
        return M

    def _springs(self):
        """Every spring-damper: (rows (S, 8), stiffness (S,), damping (S,), {group name: row indices})."""
        p = self.params
        unit = np.eye(len(DOF_NAMES))
        rows, stiffness, damping = [], [], []
        for x, y in p.cup_positions_xy_m:
            J = self._point_jacobian(np.array([x, y, p.cup_plane_z_m]), ())
            rows += [J[0], J[1], J[2], unit[5]]
            stiffness += [p.cup_planar_stiffness_n_m, p.cup_planar_stiffness_n_m, p.cup_normal_stiffness_n_m,
                          p.cup_torsion_stiffness_n_m_rad]
            damping += [p.cup_planar_damping_n_s_m, p.cup_planar_damping_n_s_m, p.cup_normal_damping_n_s_m,
                        p.cup_torsion_damping_n_m_s_rad]
        rows += [unit[_Y_JOINT], unit[_X_JOINT]]
        stiffness += [p.y_joint_stiffness_n_m, p.x_joint_stiffness_n_m]
        damping += [p.y_joint_damping_n_s_m, p.x_joint_damping_n_s_m]
        n_cups = len(p.cup_positions_xy_m)
        cup_rows = np.arange(4 * n_cups).reshape(n_cups, 4)
        groups = {'cup shear': cup_rows[:, :2].ravel(), 'cup normal': cup_rows[:, 2], 'cup torsion': cup_rows[:, 3],
                  'Y joint': [4 * n_cups], 'X joint': [4 * n_cups + 1]}
        return np.array(rows), np.array(stiffness), np.array(damping), groups

    # -- state space --------------------------------------------------------------------------------
    def state_space_matrices(self):
        """(A, B, C, D) of the continuous model: 16 states, 3 force inputs (N), 9 outputs (m, m/s, m/s^2)."""
        n = len(DOF_NAMES)
        M_inv = np.linalg.inv(self.mass_matrix)
        J = self.nose_jacobian
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-M_inv @ self.stiffness_matrix, -M_inv @ self.damping_matrix]])
        B = np.vstack([np.zeros((n, 3)), M_inv @ J.T])
        C = np.vstack([np.hstack([J, np.zeros((3, n))]),
                       np.hstack([np.zeros((3, n)), J]),
                       J @ A[n:]])
        D = np.vstack([np.zeros((6, 3)), J @ B[n:]])
        return A, B, C, D

    def state_space(self):
        """Continuous python-control ``StateSpace``: inputs Fx, Fy, Fz (N) at the nose; outputs x, y, z (m),
        vx, vy, vz (m/s), ax, ay, az (m/s^2) of the nose in {0}."""
        return control.ss(*self.state_space_matrices(), inputs=list(INPUT_NAMES), outputs=list(OUTPUT_NAMES),
                          states=list(DOF_NAMES) + [f'd{d}' for d in DOF_NAMES], name='acme_structure')

    def discrete_matrices(self, dt_s, hold='zoh'):
        """(A, B, C, D) discretised at sample period ``dt_s`` (s) with a zero- or first-order hold."""
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f'dt_s > 0 expected, got {dt_s}')
        if hold not in ('zoh', 'foh'):
            raise ValueError(f"hold 'zoh' or 'foh' expected, got {hold!r}")
        return scipy.signal.cont2discrete(self.state_space_matrices(), dt_s, method=hold)[:4]

    def discrete(self, dt_s):
        """Zero-order-hold discretisation at sample period ``dt_s`` (s): python-control ``StateSpace``,
        same inputs and outputs."""
        return control.ss(*self.discrete_matrices(dt_s), dt_s, inputs=list(INPUT_NAMES),
                          outputs=list(OUTPUT_NAMES), name='acme_structure_zoh')

    def simulate(self, forces_n, dt_s, x0=None, hold='zoh'):
        """Response to nose forces sampled every ``dt_s``, exact for held (``'zoh'``) or linearly
        interpolated (``'foh'``, for ramps) input.

        The discretised system is run in its modal coordinates, one first-order recursion per
        eigenvalue through ``scipy.signal.lfilter`` (compiled), which is what makes long
        simulations cheap.

        Parameters
        ----------
        forces_n : array_like, shape (N, 3)
            (Fx, Fy, Fz) at the nose, N; sample k is held over [k dt, (k + 1) dt).
        dt_s : float
            Sample period, s.
        x0 : array_like, shape (16,), optional
            Initial state [u, du/dt]; default at rest (the only choice with ``hold='foh'``).
        hold : {'zoh', 'foh'}
            Zero-order hold (the sample is held) or first-order hold (straight lines between samples).

        Returns
        -------
        ndarray, shape (N, 9)
            Nose x, y, z (m), vx, vy, vz (m/s), ax, ay, az (m/s^2) at the sample instants.
        """
        forces = np.asarray(forces_n, dtype=float)
        if forces.ndim != 2 or forces.shape[1] != 3:
            raise ValueError(f'forces_n of shape (N, 3) expected, got {forces.shape}')
        if hold == 'foh' and x0 is not None:
            raise ValueError("x0 is only supported with hold='zoh' (the first-order hold shifts the state)")
        A_d, B_d, C_d, D_d = self.discrete_matrices(dt_s, hold)
        eigenvalues, V = np.linalg.eig(A_d)
        V_inv = np.linalg.inv(V)
        # A real system's modes come in conjugate pairs: run one of each, count it twice.
        keep = eigenvalues.imag >= -1e-12 * np.abs(eigenvalues)
        weight = np.where(eigenvalues[keep].imag > 1e-12 * np.abs(eigenvalues[keep]), 2.0, 1.0)
        eigenvalues, V, V_inv = eigenvalues[keep], V[:, keep], V_inv[keep]
        drive = V_inv @ B_d @ forces.T                       # (modes, N) modal inputs
        modal = np.empty(drive.shape, dtype=complex)
        z0 = np.zeros(len(eigenvalues), dtype=complex) if x0 is None else V_inv @ np.asarray(x0, dtype=float)
        modal[:, 0] = z0
        for i, lam in enumerate(eigenvalues):
            # z[k] = lam z[k-1] + drive[k-1] from z[0] = z0 (zi carries lam z0 into z[1]).
            modal[i, 1:] = scipy.signal.lfilter([1.0], [1.0, -lam], drive[i, :-1], zi=[lam * z0[i]])[0]
        return ((C_d @ V * weight) @ modal).real.T + forces @ D_d.T

    # -- modal and frequency-domain figures -------------------------------------------------------
    def modes(self):
        """Undamped modes: (frequencies (8,) in Hz ascending, mass-normalised shapes (8, 8) as columns)."""
        eigenvalues, shapes = scipy.linalg.eigh(self.stiffness_matrix, self.mass_matrix)
        return np.sqrt(np.maximum(eigenvalues, 0.0)) / (2.0 * math.pi), shapes

    def natural_frequencies_hz(self):
        """Undamped natural frequencies of the eight modes, Hz, ascending."""
        return self.modes()[0]

    def strain_energy_shares(self):
        """Share of each spring group in each mode's strain energy.

        Returns
        -------
        dict of str to ndarray, shape (8,)
            Keys 'cup shear', 'cup normal', 'cup torsion', 'Y joint', 'X joint'; per mode the shares sum to 1.
        """
        _, shapes = self.modes()
        energy = self._spring_stiffness[:, None] * (self._spring_rows @ shapes) ** 2
        total = energy.sum(axis=0)
        return {name: energy[rows].sum(axis=0) / total for name, rows in self._spring_groups.items()}

    def nose_participation(self):
        """(3, 8) share of each mode in the nose's static compliance along x, y, z (rows sum to 1)."""
        _, shapes = self.modes()
        freqs_rad = 2.0 * math.pi * self.natural_frequencies_hz()
        modal = (self.nose_jacobian @ shapes) ** 2 / freqs_rad ** 2
        return modal / modal.sum(axis=1, keepdims=True)

    def frf(self, frequencies_hz, quantity='displacement'):
        """Frequency response from nose force to nose motion.

        Parameters
        ----------
        frequencies_hz : array_like, shape (F,)
        quantity : {'displacement', 'velocity', 'acceleration'}
            m/N, (m/s)/N or (m/s^2)/N.

        Returns
        -------
        ndarray, complex, shape (F, 3, 3)
            ``H[f, i, j]``: response along axis i to force along axis j.
        """
        kinds = ('displacement', 'velocity', 'acceleration')
        if quantity not in kinds:
            raise ValueError(f'quantity in {kinds} expected, got {quantity!r}')
        omega = 2.0 * math.pi * np.asarray(frequencies_hz, dtype=float)
        s = 1j * omega[:, None, None]
        J = self.nose_jacobian
        # Receptance (K + s C + s^2 M)^-1 solved per frequency: cheaper than the 16-state form.
        Z = self.stiffness_matrix + s * self.damping_matrix + s ** 2 * self.mass_matrix
        H = J @ np.linalg.solve(Z, np.broadcast_to(J.T, Z.shape[:-1] + (3,)))
        return H * (s ** kinds.index(quantity))

    def static_compliance_m_n(self):
        """(3, 3) static nose compliance J K^-1 J^T, m/N."""
        J = self.nose_jacobian
        return J @ np.linalg.solve(self.stiffness_matrix, J.T)

    def resonances_hz(self, axis, f_min_hz=0.1, f_max_hz=300.0, min_prominence_db=3.0, min_level_db=-50.0):
        """Peak frequencies of the nose's driving-point displacement FRF along ``axis``.

        A peak counts when it stands ``min_prominence_db`` above its surroundings and is no more than
        ``-min_level_db`` dB below the highest peak in [f_min_hz, f_max_hz] (the thesis reads the
        prominent peaks off its Bode plots, Figure 4-17).

        Returns
        -------
        ndarray
            Peak frequencies in Hz, ascending, refined on a fine grid around each peak.
        """
        i = _axis_index(axis)
        freqs = np.geomspace(f_min_hz, f_max_hz, 6000)
        mag_db = 20.0 * np.log10(np.abs(self.frf(freqs)[:, i, i]))
        peaks, _ = scipy.signal.find_peaks(mag_db, prominence=min_prominence_db)
        peaks = [p for p in peaks if mag_db[p] >= mag_db[peaks].max() + min_level_db] if len(peaks) else []
        refined = []
        for p in peaks:
            fine = np.linspace(freqs[max(p - 1, 0)], freqs[min(p + 1, len(freqs) - 1)], 401)
            refined.append(fine[np.argmax(np.abs(self.frf(fine)[:, i, i]))])
        return np.array(refined)
