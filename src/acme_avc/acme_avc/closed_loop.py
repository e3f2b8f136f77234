"""Structure + voice coil damper + sensors + controller, simulated in lockstep at the loop rate.

:class:`CoupledPlant` joins the structural model (nose force [Fx, Fy, Fz] in; nose displacement,
velocity and acceleration out) with the damper of :mod:`acme_avc.actuator` on the nose X axis and
discretises the result with a zero-order hold. Its inputs are ``[F_cmd, F_stop, Fx, Fy, Fz]``: the
coil force command (reached through the 530 Hz lag), the end-stop force on the moving mass, and
the drilling load at the nose.

:func:`simulate` runs the nonlinear loop one sample at a time: sensors with noise and latency, the
controller, the peak/thermal force limiter, the end stops. It splits the state into the response
to the load alone (linear, computed in one pass: that is also the uncontrolled response, damper
fitted and switched off) and the response to the damper's forces (stepped in the loop), so each
sample costs one small matrix-vector product.

:func:`linear_loop` is the same loop without limits, noise or stops, as one discrete linear system:
for the stability check of a gain set, the gain search, and the feedforward's secondary path.
"""
from dataclasses import dataclass, replace
import math

import numpy as np
import scipy.linalg
import scipy.signal

from .actuator import ForceLimiter, H2W_NCM01_19_050_2I, VcaLimits, end_stop_force
from .sensors import SensorSpec

__all__ = ['CoupledPlant', 'DamperPlant', 'ClosedLoopResult', 'LinearLoop', 'simulate', 'linear_loop', 'linear_response',
           'UnstableLoopError']

# Rows of the structural model's outputs (issue 5 API): displacement, velocity, acceleration x y z.
_STRUCT_X, _STRUCT_V, _STRUCT_A = 0, 3, 6


class UnstableLoopError(ValueError):
    """A controller's gains make the closed loop unstable on the model."""


class CoupledPlant:
    """The structure with the damper on the nose, continuous and discretised at ``dt_s``.

    Parameters
    ----------
    structure_ss : control.StateSpace or (A, B, C, D)
        Structural model *including* the damper casing as nose mass; 3 inputs (nose force, N) and
        9 outputs (nose x, y, z displacement m, velocity m/s, acceleration m/s^2).
    dt_s : float
        Loop sample period, s.
    rating : VcaRating

    Attributes
    ----------
    A, B, C, D : ndarray
        Discrete model; states ``[structure..., s, ds/dt, F_coil]``; inputs
        ``[F_cmd, F_stop, Fx, Fy, Fz]``; outputs ``OUTPUTS``.
    Ac, Bc, Cc, Dc : ndarray
        The continuous model.
    """

    INPUTS = ('force_cmd_n', 'stop_force_n', 'load_x_n', 'load_y_n', 'load_z_n')
    OUTPUTS = ('nose_accel_x_m_s2', 'nose_vel_x_m_s', 'nose_x_m', 'stroke_m', 'stroke_rate_m_s', 'coil_force_n')

    def __init__(self, structure_ss, dt_s, rating=H2W_NCM01_19_050_2I):
        if not (dt_s > 0.0):
            raise ValueError(f'dt_s > 0 expected, got {dt_s!r}')
        if hasattr(structure_ss, 'A'):
            structure_ss = (structure_ss.A, structure_ss.B, structure_ss.C, structure_ss.D)
        A, B, C, D = (np.asarray(matrix, dtype=float) for matrix in structure_ss)
        if B.shape[1] != 3 or C.shape[0] != 9:
            raise ValueError(f'structural model with 3 inputs and 9 outputs expected, got '
                             f'{B.shape[1]} inputs and {C.shape[0]} outputs')
        self.rating = rating
        self.dt_s = float(dt_s)
        n = A.shape[0]
        self.n_structure = n
        self.i_stroke, self.i_stroke_rate, self.i_coil = n, n + 1, n + 2
        m, k, c = rating.moving_mass_kg, rating.stiffness_n_m, rating.damping_n_s_m
        nz, nw = n + 3, 5
        # Q = F_coil + F_stop - k s - c ds/dt: force on the moving mass; the nose gets -Q.
        q_z = np.zeros(nz)
        q_z[[n, n + 1, n + 2]] = (-k, -c, 1.0)
        q_w = np.array([0.0, 1.0, 0.0, 0.0, 0.0])
        f_z = np.zeros((3, nz))
        f_z[0] = -q_z
        f_w = np.zeros((3, nw))
        f_w[0] = -q_w
        f_w[0, 2] = f_w[1, 3] = f_w[2, 4] = 1.0
        a_z = C[_STRUCT_A] @ np.hstack([np.eye(n), np.zeros((n, 3))]) + D[_STRUCT_A] @ f_z
        a_w = D[_STRUCT_A] @ f_w
        Ac = np.zeros((nz, nz))
        Bc = np.zeros((nz, nw))
        Ac[:n, :n] = A
        Ac[:n] += B @ f_z
        Bc[:n] = B @ f_w
        Ac[n, n + 1] = 1.0
        Ac[n + 1] = q_z / m - a_z
        Bc[n + 1] = q_w / m - a_w
        wb = 2.0 * math.pi * rating.bandwidth_hz
        Ac[n + 2, n + 2] = -wb
        Bc[n + 2, 0] = wb
        Cc = np.zeros((6, nz))
        Dc = np.zeros((6, nw))
        Cc[0], Dc[0] = a_z, a_w
        for row, struct_row in ((1, _STRUCT_V), (2, _STRUCT_X)):
            Cc[row, :n] = C[struct_row]
            Cc[row] += D[struct_row] @ f_z
            Dc[row] = D[struct_row] @ f_w
        Cc[3, n] = Cc[4, n + 1] = Cc[5, n + 2] = 1.0
        self.Ac, self.Bc, self.Cc, self.Dc = Ac, Bc, Cc, Dc
        block = np.zeros((nz + nw, nz + nw))
        block[:nz, :nz], block[:nz, nz:] = Ac, Bc
        phi = scipy.linalg.expm(block * self.dt_s)
        self.A, self.B = phi[:nz, :nz], phi[:nz, nz:]
        self.C, self.D = Cc, Dc

    @property
    def n_states(self):
        """Number of states of the coupled model."""
        return self.A.shape[0]

    def load_response(self, load_n):
        """Response to the load (samples, 3) N alone, coil off: outputs (samples, 6) and states (samples, n)."""
        load_n = _as_load(load_n)
        u = np.zeros((load_n.shape[0], 5))
        u[:, 2:] = load_n
        return linear_response(self.A, self.B, self.C, self.D, u, return_states=True)


def _as_load(load_n):
    load_n = np.asarray(load_n, dtype=float)
    if load_n.ndim != 2 or load_n.shape[1] != 3 or not np.all(np.isfinite(load_n)):
        raise ValueError(f'load of shape (samples, 3) in N, finite, expected, got shape {load_n.shape}')
    return load_n


def linear_response(A, B, C, D, u, return_states=False):
    """Response of x[k+1] = A x + B u[k], y = C x + D u from x[0] = 0 (C-speed, through the modes).

    The system is diagonalised and each mode run through ``scipy.signal.lfilter``; if the eigenvector
    basis is ill-conditioned the plain recursion is used instead.

    Parameters
    ----------
    u : ndarray, shape (samples, inputs)

    Returns
    -------
    y : ndarray, shape (samples, outputs)
        With ``return_states``, also x : ndarray, shape (samples, states).
    """
    u = np.asarray(u, dtype=float)
    lam, V = np.linalg.eig(A)
    cond = np.linalg.cond(V)
    if cond < 1e8:
        bm = np.linalg.solve(V, B.astype(complex)) @ u.T
        xm = np.empty_like(bm)
        for i, pole in enumerate(lam):
            xm[i] = scipy.signal.lfilter([0.0, 1.0], [1.0, -pole], bm[i])
        x = (V @ xm).real.T
    else:
        x = np.empty((u.shape[0], A.shape[0]))
        xi = np.zeros(A.shape[0])
        Bu = u @ B.T
        for k in range(u.shape[0]):
            x[k] = xi
            xi = A @ xi + Bu[k]
    y = x @ C.T + u @ D.T
    return (y, x) if return_states else y


@dataclass
class ClosedLoopResult:
    """One closed-loop run, every array sampled at the loop rate (length = samples).

    Attributes
    ----------
    t_s : ndarray
    accel_x_m_s2, accel_x_uncontrolled_m_s2 : ndarray
        Nose X acceleration with the controller and with the damper switched off, m/s^2.
    force_n : ndarray
        Coil force command after the limiter, N.
    coil_force_n : ndarray
        Coil force reached (after the 530 Hz lag), N.
    stroke_m : ndarray
        Moving-mass position relative to centre, m.
    thermal_rms_n : ndarray
        RMS of the force over the thermal window, N.
    force_saturated, at_stop : ndarray of bool
        Limiter active; moving mass beyond the stroke (on an end stop).
    gain : ndarray
        Supervisor output gain (1 when no supervisor).
    """

    t_s: np.ndarray
    accel_x_m_s2: np.ndarray
    accel_x_uncontrolled_m_s2: np.ndarray
    force_n: np.ndarray
    coil_force_n: np.ndarray
    stroke_m: np.ndarray
    thermal_rms_n: np.ndarray
    force_saturated: np.ndarray
    at_stop: np.ndarray
    gain: np.ndarray
    trip_reason: str = ''


class DamperPlant:
    """The coupled plant stepped one sample at a time under a known load record: the lockstep core.

    The response to the load alone (which is also the uncontrolled response) is either computed in
    one pass over the record (``streamed=False``, for the comparison runs) or stepped alongside
    (``streamed=True``, for the node: the load record then repeats without the response jumping
    back to rest at the wrap). Each :meth:`apply` advances the response to the damper's forces by
    one sample, applying the force limiter and the end stops. ``read`` gives the sensors' delayed,
    noisy values.

    Parameters
    ----------
    plant : CoupledPlant
    load_n : ndarray, shape (samples, 3)
        Nose load [Fx, Fy, Fz], N.
    limits : VcaLimits
    sensors : SensorSpec
    streamed : bool
        Step the load response online and repeat the load record (see above).
    gravity_axis_m_s2 : float
        Gravity along the damper axis (+X), m/s^2 (g sin(tilt) with the nose tilted): a constant
        force on the moving mass, and the accelerometer reads specific force, ``a - g_axis``. The
        run starts at rest in the equilibrium it sets (the moving mass sagging on its suspension).

    Attributes
    ----------
    accel_m_s2, accel_uncontrolled_m_s2 : float
        True nose X acceleration of the last sample, with and without the damper's force.
    stroke_m : float
        True stroke at the last sample.
    force_n : float
        Last force after the limiter.
    force_saturated, at_stop : bool
        Whether the limiter cut the last command; whether the mass was on a stop.
    fresh : bool
        A new sample each period (always, for the model; a hardware driver reports it).
    """

    fresh = True

    def __init__(self, plant, load_n, limits, sensors, streamed=False, gravity_axis_m_s2=0.0):
        load_n = _as_load(load_n)
        self.gravity_axis_m_s2 = float(gravity_axis_m_s2)
        self._gravity_force_n = plant.rating.moving_mass_kg * self.gravity_axis_m_s2
        self.plant = plant
        self.limits = limits.check_against(plant.rating)
        # The stop force enters one sample late (explicitly): keep the contact's natural frequency
        # and damping well inside what that step integrates stably (at 5 kHz the rated stops fit).
        m, dt = plant.rating.moving_mass_kg, plant.dt_s
        self.rating = replace(plant.rating,
                              stop_stiffness_n_m=min(plant.rating.stop_stiffness_n_m, m * (0.3 / dt) ** 2),
                              stop_damping_n_s_m=min(plant.rating.stop_damping_n_s_m, 0.3 * m / dt))
        self.samples = load_n.shape[0]
        self._load_response = (_StreamedLoadResponse if streamed else _PrecomputedLoadResponse)(plant, load_n)
        n = plant.n_states
        self._n = n
        self._i_stroke, self._i_rate, self._i_coil = plant.i_stroke, plant.i_stroke_rate, plant.i_coil
        # One product gives x_u[k+1] and the damper part of the acceleration output.
        self._M = np.zeros((n + 1, n + 2))
        self._M[:n, :n], self._M[:n, n:] = plant.A, plant.B[:, :2]
        self._M[n, :n], self._M[n, n:] = plant.C[0], plant.D[0, :2]
        self._limiter = ForceLimiter(limits, plant.dt_s)
        self._sensors = sensors
        self.reset()

    def reset(self):
        """Back to rest at the start of the load record, cold coil, sensors reading the rest state."""
        self._rest = np.linalg.solve(np.eye(self._n) - self.plant.A, self.plant.B[:, 1] * self._gravity_force_n)
        self._xu = np.zeros(self._n + 2)
        self._xu[:self._n] = self._rest
        self._out = np.empty(self._n + 1)
        self._load_response.reset()
        self._limiter.reset()
        rest_stroke = float(self._rest[self._i_stroke])
        self._accel_sensor = self._sensors.accelerometer(self.plant.dt_s, -self.gravity_axis_m_s2)
        self._position_sensor = self._sensors.position_sensor(rest_stroke)
        self.accel_m_s2 = self.accel_uncontrolled_m_s2 = self.force_n = 0.0
        self.stroke_m = rest_stroke
        self.force_saturated = self.at_stop = False

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis from now on, m/s^2 (the nose tilted while the loop runs)."""
        self.gravity_axis_m_s2 = float(gravity_axis_m_s2)
        self._gravity_force_n = self.plant.rating.moving_mass_kg * self.gravity_axis_m_s2

    @property
    def thermal_rms_n(self):
        """RMS force over the thermal window, N."""
        return self._limiter.thermal_rms_n

    @property
    def uncontrolled_record_m_s2(self):
        """Uncontrolled nose X acceleration over the whole record (precomputed runs only), m/s^2."""
        return np.asarray(self._load_response.accel_m_s2)

    @property
    def coil_force_n(self):
        """Coil force reached (after the actuator's lag), N."""
        return self._xu[self._i_coil]

    def read(self):
        """(accel_m_s2, stroke_m) as measured, ``latency_samples`` late."""
        return self._accel_sensor.read(), self._position_sensor.read()

    def apply(self, command_n):
        """Apply a force command for one sample period and advance the plant by one sample."""
        xu = self._xu
        n = self._n
        a_uncontrolled, stroke_d, rate_d = self._load_response.advance()
        # Python floats out of the state vector: numpy scalars would slow every operation downstream.
        s = float(xu[self._i_stroke]) + stroke_d
        s_rate = float(xu[self._i_rate]) + rate_d
        stop = end_stop_force(s, s_rate, self.rating) if abs(s) > self.rating.stroke_m else 0.0
        f = self._limiter.limit(command_n)
        xu[n] = f
        xu[n + 1] = stop + self._gravity_force_n
        out = self._out
        np.dot(self._M, xu, out=out)
        a = float(out[n]) + a_uncontrolled
        xu[:n] = out[:n]
        self._accel_sensor.sample(a - self.gravity_axis_m_s2)
        self._position_sensor.sample(s)
        self.accel_m_s2, self.accel_uncontrolled_m_s2, self.stroke_m, self.force_n = a, a_uncontrolled, s, f
        self.force_saturated, self.at_stop = self._limiter.saturated, stop != 0.0
        return f


class _PrecomputedLoadResponse:
    """Uncontrolled (acceleration, stroke, stroke rate) per sample, computed for the whole record."""

    def __init__(self, plant, load_n):
        y, x = plant.load_response(load_n)
        self.accel_m_s2 = y[:, 0].tolist()
        self._stroke = x[:, plant.i_stroke].tolist()
        self._rate = x[:, plant.i_stroke_rate].tolist()
        self._samples = len(self.accel_m_s2)

    def reset(self):
        self._k = 0

    def advance(self):
        k = self._k
        self._k = k + 1 if k + 1 < self._samples else 0
        return self.accel_m_s2[k], self._stroke[k], self._rate[k]


class _StreamedLoadResponse:
    """The same, stepped one sample at a time with the load record repeating."""

    def __init__(self, plant, load_n):
        n = plant.n_states
        self._n = n
        self._load = load_n
        self._samples = load_n.shape[0]
        self._M = np.zeros((n + 1, n + 3))
        self._M[:n, :n], self._M[:n, n:] = plant.A, plant.B[:, 2:]
        self._M[n, :n], self._M[n, n:] = plant.C[0], plant.D[0, 2:]
        self._i_stroke, self._i_rate = plant.i_stroke, plant.i_stroke_rate

    def reset(self):
        self._k = 0
        self._x = np.zeros(self._n + 3)
        self._out = np.empty(self._n + 1)

    def advance(self):
        x, n, k = self._x, self._n, self._k
        x[n:] = self._load[k]
        stroke, rate = x[self._i_stroke], x[self._i_rate]
        np.dot(self._M, x, out=self._out)
        x[:n] = self._out[:n]
        self._k = k + 1 if k + 1 < self._samples else 0
        return float(self._out[n]), float(stroke), float(rate)


def simulate(plant, controller, load_n, limits=None, sensors=SensorSpec(), supervisor=None, gravity_axis_m_s2=0.0):
    """Run the loop in lockstep with the plant over the whole load record.

    Parameters
    ----------
    plant : CoupledPlant
    controller : object with ``reset()`` and ``step(accel_m_s2, stroke_m) -> force_n``, or None
        (coil off).
    load_n : ndarray, shape (samples, 3)
        Nose load [Fx, Fy, Fz] at each sample, N.
    limits : VcaLimits, optional
        Defaults to the full rating.
    sensors : SensorSpec
    supervisor : Supervisor, optional
        Scales the command by its gain each sample (ramps off on a trip).
    gravity_axis_m_s2 : float
        Gravity along the damper axis (see :class:`DamperPlant`); told to the controller through
        its ``set_gravity`` when it has one (the tilts come with ``joint_states``).

    Returns
    -------
    ClosedLoopResult
    """
    limits = limits or VcaLimits.from_rating(plant.rating)
    damper = DamperPlant(plant, load_n, limits, sensors, gravity_axis_m_s2=gravity_axis_m_s2)
    samples = damper.samples
    if controller is not None:
        if hasattr(controller, 'set_gravity'):
            controller.set_gravity(gravity_axis_m_s2)
        controller.reset()
    if supervisor is not None:
        supervisor.reset()
    columns = np.empty((samples, 5))
    flags = np.zeros((samples, 2), dtype=bool)
    gain_trace = np.ones(samples)
    step = controller.step if controller is not None else None
    read, apply = damper.read, damper.apply
    gain = 1.0
    for k in range(samples):
        a_meas, s_meas = read()
        command = step(a_meas, s_meas) if step is not None else 0.0
        if supervisor is not None:
            gain = supervisor.update(a_meas, s_meas, damper.at_stop, True, False)
            command *= gain
        coil = damper.coil_force_n
        apply(command)
        columns[k] = (damper.accel_m_s2, damper.force_n, coil, damper.stroke_m, damper.thermal_rms_n)
        flags[k] = (damper.force_saturated, damper.at_stop)
        gain_trace[k] = gain
    return ClosedLoopResult(np.arange(samples) * plant.dt_s, columns[:, 0], damper.uncontrolled_record_m_s2,
                            columns[:, 1], columns[:, 2], columns[:, 3], columns[:, 4], flags[:, 0], flags[:, 1],
                            gain_trace, supervisor.reason if supervisor is not None else '')


@dataclass
class LinearLoop:
    """The loop as one discrete linear system (no limits, noise or stops).

    Inputs ``[Fx, Fy, Fz, F_extra]`` (load at the nose, and a force added to the controller's
    output); outputs ``[nose_accel_x, force_cmd, stroke, accel_seen_by_controller]``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt_s: float

    @property
    def spectral_radius(self):
        """Largest pole magnitude (< 1 when stable)."""
        return float(np.max(np.abs(np.linalg.eigvals(self.A)))) if self.A.size else 0.0

    def frequency_response(self, frequency_hz, output, input_):
        """Complex response of output index ``output`` to input index ``input_`` at the frequencies."""
        z = np.exp(2j * math.pi * np.atleast_1d(np.asarray(frequency_hz, dtype=float)) * self.dt_s)
        n = self.A.shape[0]
        eye = np.eye(n)
        return np.array([self.C[output] @ np.linalg.solve(zi * eye - self.A, self.B[:, input_])
                         + self.D[output, input_] for zi in z])

    def response(self, load_n):
        """Outputs (samples, 4) for a load record (samples, 3) N."""
        load_n = _as_load(load_n)
        u = np.hstack([load_n, np.zeros((load_n.shape[0], 1))])
        return linear_response(self.A, self.B, self.C, self.D, u)


def linear_loop(plant, controller_ss, latency_samples=1):
    """Close ``plant`` with a linear controller through a delay of ``latency_samples`` samples.

    Parameters
    ----------
    plant : CoupledPlant
    controller_ss : tuple (Ak, Bk, Ck, Dk)
        Discrete controller at the plant's rate, inputs [accel_m_s2, stroke_m], output force_n.
    latency_samples : int

    Returns
    -------
    LinearLoop
    """
    Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(mat, dtype=float)) for mat in controller_ss)
    nk = Ak.shape[0] if Ak.size else 0
    Ak = Ak.reshape(nk, nk)
    Bk, Ck, Dk = Bk.reshape(nk, 2), Ck.reshape(1, nk), Dk.reshape(1, 2)
    n = plant.n_states
    L = int(latency_samples)
    nd = 2 * L
    N = n + nd + nk
    A = np.zeros((N, N))
    B = np.zeros((N, 4))
    C = np.zeros((4, N))
    D = np.zeros((4, 4))
    # Measurement m[k] = [accel_x, stroke] = Cm z + Dm_load load (no stops; the command enters through the lag).
    Cm = plant.C[[0, 3]]
    Dm = plant.D[[0, 3]][:, 2:]
    # Delay line d_1..d_L (2 each); the controller reads d_L = m[k-L].
    i_dl = n + 2 * (L - 1)
    i_k = n + nd
    # Force command F = Ck xk + Dk d_L + F_extra
    f_row = np.zeros(N)
    f_row[i_dl:i_dl + 2] = Dk[0]
    f_row[i_k:] = Ck[0]
    A[:n, :n] = plant.A
    A[:n] += np.outer(plant.B[:, 0], f_row)
    B[:n, :3] = plant.B[:, 2:]
    B[:n, 3] = plant.B[:, 0]
    A[n:n + 2, :n] = Cm
    B[n:n + 2, :3] = Dm
    for j in range(1, L):
        A[n + 2 * j:n + 2 * j + 2, n + 2 * (j - 1):n + 2 * j] = np.eye(2)
    if nk:
        A[i_k:, i_k:] = Ak
        A[i_k:, i_dl:i_dl + 2] = Bk
    C[0, :n], D[0, :3] = plant.C[0], plant.D[0, 2:]
    C[1], D[1, 3] = f_row, 1.0
    C[2, :n], D[2, :3] = plant.C[3], plant.D[3, 2:]
    C[3, i_dl] = 1.0
    return LinearLoop(A, B, C, D, plant.dt_s)
