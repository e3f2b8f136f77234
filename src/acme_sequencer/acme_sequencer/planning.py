"""Planning a job: hole order, clearance heights and the cycle-time estimate (pure, SI units).

Travel between holes is timed the way the machine moves: the two CoreXY motors run at once, so an
X-Y move lasts as long as the larger motor move (|dLA| or |dLB|, each a trapezoidal profile at the
thesis' 62 mm/s); the tilts move during the X-Y move, so a segment lasts as long as the slower of
the two. Z retracts only to a clearance height above the panel between holes, never to home.

The order minimises the total travel time from the start pose: the best of a nearest-neighbour tour
and the serpentines by rows and by columns (a grid's optimum), improved by 2-opt moves between near
holes (neighbour lists from a KD-tree, an open path from the start) within a time budget. Memory and
time grow as N log N: no N x N matrix.
"""
import functools
import math
import time
from dataclasses import dataclass, fields

import numpy as np

from .sequence import Phase

__all__ = ['ActuatorSpeeds', 'CycleParams', 'CycleEstimate', 'HOLE_PHASES', 'move_time_s', 'travel_time_s',
           'order_holes', 'retract_d1_m', 'estimate_cycle']

#: The phases of one hole, in order, as the estimate reports them.
HOLE_PHASES = (Phase.POSITIONING, Phase.CLAMPING, Phase.DRILLING, Phase.RETRACTING)
_Z, _LA, _LB, _TB, _TA = range(5)


def _require_positive(instance):
    for f in fields(instance):
        value = getattr(instance, f.name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f'{f.name}: expected a positive finite number, got {value!r}')


@dataclass(frozen=True)
class ActuatorSpeeds:
    """Speed and acceleration limits the plan assumes (thesis 3.7; defaults match the sim bridge).

    Attributes
    ----------
    xy_motor_speed_m_s, xy_motor_accel_m_s2 : float
        CoreXY motor belt speed (thesis 3.7: 62 mm/s), m/s, and acceleration, m/s^2.
    z_speed_m_s, z_accel_m_s2 : float
        Z actuator speed (6-10 mm/s), m/s, and acceleration, m/s^2.
    tilt_speed_rad_s, tilt_accel_rad_s2 : float
        Tilt speed (5.5 rev/min), rad/s, and acceleration, rad/s^2.
    """

    xy_motor_speed_m_s: float = 0.062
    xy_motor_accel_m_s2: float = 0.5
    z_speed_m_s: float = 0.010
    z_accel_m_s2: float = 1.0
    tilt_speed_rad_s: float = 5.5 * 2 * math.pi / 60
    tilt_accel_rad_s2: float = 3.0

    def __post_init__(self):
        _require_positive(self)

    @classmethod
    def from_joint_limits(cls, max_velocity, max_acceleration):
        """The speeds of per-joint limits in the order (d1, LA, LB, theta4, theta5) (the bridge's
        ``machine_state``): the slower CoreXY motor and the slower tilt."""
        v, a = [float(x) for x in max_velocity], [float(x) for x in max_acceleration]
        if len(v) != 5 or len(a) != 5:
            raise ValueError(f'expected 5 joint limits each, got {len(v)} speeds and {len(a)} accelerations')
        return cls(min(v[_LA], v[_LB]), min(a[_LA], a[_LB]), v[_Z], a[_Z], min(v[_TB], v[_TA]), min(a[_TB], a[_TA]))


@dataclass(frozen=True)
class CycleParams:
    """Process parameters of one hole (m, N, s)."""

    clearance_m: float = 0.003
    clamp_force_threshold_n: float = 700.0
    #: Expected press depth past contact to build the clamp force (770 N / 2.77e6 N/m, Appendix C).
    clamp_press_depth_m: float = 0.0003
    drill_time_s: float = 5.0
    #: Fixed time per hole the plant does not show in the motion model (valve switching, settling).
    per_hole_overhead_s: float = 0.1

    def __post_init__(self):
        _require_positive(self)


@dataclass(frozen=True)
class CycleEstimate:
    """Estimated duration of a job: per hole and phase (s), plus the totals."""

    order: tuple
    #: (N, 4) s, columns in the order of :data:`HOLE_PHASES`.
    phase_times_s: np.ndarray

    @property
    def per_hole_s(self):
        """(N,) s per hole."""
        return self.phase_times_s.sum(axis=1)

    @property
    def total_s(self):
        """Total time of all holes, s (without homing and attachment)."""
        return float(self.phase_times_s.sum())

    def mean_by_phase_s(self):
        """Mean time per hole of each phase, {Phase: s}."""
        if not len(self.order):
            return {phase: 0.0 for phase in HOLE_PHASES}
        return {phase: float(t) for phase, t in zip(HOLE_PHASES, self.phase_times_s.mean(axis=0))}

    @functools.cached_property
    def _left_after_s(self):
        """(N + 1,) s: estimated time of the holes from each position on (O(1) per feedback message)."""
        per_hole = self.phase_times_s.sum(axis=1)
        return np.concatenate([np.cumsum(per_hole[::-1])[::-1], [0.0]])

    def remaining_s(self, done_count, current_phase_elapsed_s=0.0):
        """Estimated time left after ``done_count`` holes, less what the current hole already spent."""
        left = float(self._left_after_s[min(done_count, len(self.order))]) - current_phase_elapsed_s
        return max(left, 0.0)


def move_time_s(distance, speed, accel):
    """Duration of a rest-to-rest trapezoidal (or triangular) move, s; ``distance`` may be an array."""
    distance = np.abs(np.asarray(distance, dtype=float))
    ramp = speed * speed / accel
    return np.where(distance >= ramp, distance / speed + speed / accel, 2.0 * np.sqrt(distance / accel))


def travel_time_s(q_from, q_to, speeds=ActuatorSpeeds()):
    """Time of the X-Y-plus-tilt move between two joint vectors (Z held), s. Accepts (.., 5) arrays."""
    q_from, q_to = np.asarray(q_from, dtype=float), np.asarray(q_to, dtype=float)
    delta = np.abs(q_to - q_from)
    xy = move_time_s(np.maximum(delta[..., _LA], delta[..., _LB]), speeds.xy_motor_speed_m_s,
                     speeds.xy_motor_accel_m_s2)
    tilt = move_time_s(np.maximum(delta[..., _TB], delta[..., _TA]), speeds.tilt_speed_rad_s,
                       speeds.tilt_accel_rad_s2)
    return np.maximum(xy, tilt)


def order_holes(q, start_q, speeds=ActuatorSpeeds(), time_budget_s=2.0, neighbours=8):
    """Order holes to minimise the total travel time from ``start_q``, in memory and time ~ N log N.

    The best of a nearest-neighbour tour (over a KD-tree) and the serpentines by rows and by columns
    (a grid's optimum), improved by 2-opt moves between each hole and its ``neighbours`` nearest
    (no N x N matrix: 10,000 holes plan in a few seconds).

    Parameters
    ----------
    q : (N, 5) array
        Joint vectors of the holes (m, rad).
    start_q : (5,) array
        Where the machine is when the job starts.
    time_budget_s : float
        Wall-time budget of the 2-opt improvement (the first tour is always complete).

    Returns
    -------
    list of int
        Indices into ``q``.
    """
    q = np.asarray(q, dtype=float).reshape(-1, 5)
    count = len(q)
    if count <= 1:
        return list(range(count))
    nodes = np.vstack([np.asarray(start_q, dtype=float)[None, :], q])
    points = _metric_points(nodes, speeds)
    candidates = [_nearest_neighbour(nodes, points, speeds)]
    candidates += [np.concatenate([[0], np.asarray(tour) + 1]) for tour in _serpentines(q)]
    tour = min(candidates, key=lambda candidate: _path_cost(nodes, candidate, speeds))
    tour = _two_opt(nodes, points, np.asarray(tour, dtype=np.int64), speeds, neighbours,
                    time.monotonic() + time_budget_s)
    return [int(node) - 1 for node in tour[1:]]


def retract_d1_m(contact_d1_m, next_contact_d1_m, clearance_m, d1_max_m):
    """Z position (d1, m) between two holes: clearance above the higher of the two panel contacts."""
    return min(max(contact_d1_m, next_contact_d1_m) + clearance_m, d1_max_m)


def estimate_cycle(q, order, start_q, speeds=ActuatorSpeeds(), params=CycleParams()):
    """Estimate each hole's phases for holes ``q`` (N, 5) drilled in ``order``, from ``start_q``.

    ``q[i, 0]`` is the d1 at which the nose meets the panel at hole i. Positioning of the first hole
    also lowers Z from ``start_q`` to its clearance height.

    Returns
    -------
    CycleEstimate
    """
    q = np.asarray(q, dtype=float).reshape(-1, 5)
    order = tuple(int(i) for i in order)
    start_q = np.asarray(start_q, dtype=float)
    if not order:
        return CycleEstimate(order, np.zeros((0, len(HOLE_PHASES))))
    # Vectorised over the holes (no Python loop: 10,000 holes in milliseconds).
    target = q[list(order)]
    ceiling = start_q[_Z]  # Z never rises above the start (home): the retract height saturates there
    following_z = np.append(target[1:, _Z], target[-1, _Z])
    clear_d1 = np.minimum(target[:, _Z] + params.clearance_m, ceiling)
    retract_to = np.minimum(np.maximum(target[:, _Z], following_z) + params.clearance_m, ceiling)
    previous = np.vstack([start_q[None, :], target[:-1]])   # the travel does not depend on Z
    travel = travel_time_s(previous, target, speeds)
    travel[0] = max(travel[0], float(move_time_s(start_q[_Z] - clear_d1[0], speeds.z_speed_m_s, speeds.z_accel_m_s2)))
    press = move_time_s(params.clamp_press_depth_m, speeds.z_speed_m_s, speeds.z_accel_m_s2)
    approach = move_time_s(clear_d1 - target[:, _Z], speeds.z_speed_m_s, speeds.z_accel_m_s2)
    retract = move_time_s(retract_to - target[:, _Z] + params.clamp_press_depth_m, speeds.z_speed_m_s,
                          speeds.z_accel_m_s2)
    times = np.column_stack([travel, approach + press + params.per_hole_overhead_s,
                             np.full(len(order), params.drill_time_s), retract])
    return CycleEstimate(order, times)


def _metric_points(nodes, speeds):
    """Points whose Chebyshev distance tracks the travel time: motor A, motor B, tilts scaled to metres."""
    scale = speeds.xy_motor_speed_m_s / speeds.tilt_speed_rad_s
    return np.column_stack([nodes[:, _LA], nodes[:, _LB], nodes[:, _TB] * scale, nodes[:, _TA] * scale])


def _serpentines(q, row_tolerance_m=1e-4):
    """Boustrophedon tours of the holes by rows of X and of Y, from each corner: a grid's optimum (N log N)."""
    x, y = (q[:, _LA] + q[:, _LB]) / 2.0, (q[:, _LB] - q[:, _LA]) / 2.0
    tours = []
    for along, across in ((x, y), (y, x)):
        rows = np.round(across / row_tolerance_m)
        for across_sign in (1, -1):
            _, rank = np.unique(across_sign * rows, return_inverse=True)
            for along_sign in (1, -1):
                direction = np.where(rank % 2 == 0, along_sign, -along_sign)
                tours.append(np.lexsort((direction * along, rank)).tolist())
    return tours


def _scalar_cost(nodes, speeds):
    """``cost(u, v)``: travel time between nodes u and v (as :func:`travel_time_s`, in plain floats: fast per pair)."""
    nodes_list = nodes.tolist()
    xy_v, xy_a = speeds.xy_motor_speed_m_s, speeds.xy_motor_accel_m_s2
    tilt_v, tilt_a = speeds.tilt_speed_rad_s, speeds.tilt_accel_rad_s2
    xy_ramp, tilt_ramp = xy_v * xy_v / xy_a, tilt_v * tilt_v / tilt_a

    def cost(u, v):
        a, b = nodes_list[u], nodes_list[v]
        xy = max(abs(a[_LA] - b[_LA]), abs(a[_LB] - b[_LB]))
        tilt = max(abs(a[_TB] - b[_TB]), abs(a[_TA] - b[_TA]))
        t_xy = xy / xy_v + xy_v / xy_a if xy >= xy_ramp else 2.0 * math.sqrt(xy / xy_a)
        t_tilt = tilt / tilt_v + tilt_v / tilt_a if tilt >= tilt_ramp else 2.0 * math.sqrt(tilt / tilt_a)
        return max(t_xy, t_tilt)
    return cost


def _nearest_neighbour(nodes, points, speeds, first_k=8):
    """Greedy tour from node 0: the next hole is the quickest of the nearest unvisited (KD-tree queries).

    The tree holds the unvisited nodes and is rebuilt once half of them are visited, so a query
    rarely meets visited ones: N log N overall.
    """
    from scipy.spatial import cKDTree

    count = len(nodes)
    cost = _scalar_cost(nodes, speeds)
    visited = np.zeros(count, dtype=bool)
    visited[0] = True
    tour = [0]
    members = np.arange(1, count)
    tree = cKDTree(points[members])
    stale = 0
    current = 0
    for _ in range(count - 1):
        if stale > len(members) // 2:
            members = members[~visited[members]]
            tree = cKDTree(points[members])
            stale = 0
        k = min(first_k, len(members))
        while True:
            _, found = tree.query(points[current], k=k, p=np.inf)
            found = members[np.atleast_1d(found)]
            fresh = found[~visited[found]]
            if len(fresh) or k == len(members):
                break
            k = min(k * 4, len(members))
        here = current
        current = min(fresh.tolist(), key=lambda node: cost(here, node))
        visited[current] = True
        stale += 1
        tour.append(current)
    return np.asarray(tour, dtype=np.int64)


def _path_cost(nodes, tour, speeds):
    tour = np.asarray(tour)
    return float(travel_time_s(nodes[tour[:-1]], nodes[tour[1:]], speeds).sum())


def _two_opt(nodes, points, tour, speeds, neighbours, deadline):
    """Improve an open path with a fixed start by segment reversals between near holes (neighbour lists).

    A move reconnects node ``a`` (position i) to one of its nearest ``c`` (position j), reversing the
    path between; nodes whose edges changed are looked at again ("don't-look bits"), until no move
    helps or the time is up.
    """
    from scipy.spatial import cKDTree

    count = len(tour)
    if count < 4:
        return tour
    k = min(neighbours + 1, count)
    _, near = cKDTree(points).query(points, k=k, p=np.inf)
    near = near[:, 1:].tolist()
    cost = _scalar_cost(nodes, speeds)

    position = np.empty(count, dtype=np.int64)
    position[tour] = np.arange(count)
    last = count - 1
    queue = list(tour[1:].tolist())
    queued = set(queue)
    while queue and time.monotonic() < deadline:
        a = queue.pop()
        queued.discard(a)
        i = int(position[a])
        for c in near[a]:
            j = int(position[c])
            if j > i + 1:
                # Reverse tour[i+1 .. j]: edges (a, t[i+1]), (c, t[j+1]) -> (a, c), (t[i+1], t[j+1]).
                b = int(tour[i + 1])
                d = int(tour[j + 1]) if j < last else -1
                delta = cost(a, c) - cost(a, b)
                if d >= 0:
                    delta += cost(b, d) - cost(c, d)
                low, high = i + 1, j
            elif j < i - 1:
                # Reverse tour[j+1 .. i]: edges (c, t[j+1]), (a, t[i+1]) -> (c, a), (t[j+1], t[i+1]).
                b = int(tour[j + 1])
                d = int(tour[i + 1]) if i < last else -1
                delta = cost(c, a) - cost(c, b)
                if d >= 0:
                    delta += cost(b, d) - cost(a, d)
                low, high = j + 1, i
            else:
                continue
            if delta < -1e-12:
                tour[low:high + 1] = tour[low:high + 1][::-1].copy()
                position[tour[low:high + 1]] = np.arange(low, high + 1)
                for node in (a, b, c, d):
                    if node > 0 and node not in queued:
                        queue.append(node)
                        queued.add(node)
                break
    return tour
