"""``acme-reachable-normals``: which surface normals each kinematic model can drill along.

Samples normals leaning up to ``--lean-max-deg`` from z0 in every direction and prints, per model,
the share of the tilt-limit cone (normals leaning at most the tilt limit) it reaches and its largest
lean along x0 and y0; with ``--plot PATH`` draws both sets (the gimbal's cone, the table's fan).
Exit status: 0 done, 2 bad arguments.
"""
import math
import sys

import numpy as np

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from .geometry import KINEMATIC_MODELS, Geometry, JointLimits
from .surface import point_normal_reachability

HOLE_M = (0.2944, 0.2855, -0.01)  # the workspace centre, where no position limit interferes


def reachable_normals(model, lean_max_rad, limits=JointLimits(), samples=181):
    """(lean towards x0, lean towards y0) grids in rad and a boolean grid: normal reachable by the model."""
    samples += 1 - samples % 2  # odd: the grid has the lines through zero lean
    lean_x, lean_y = np.meshgrid(np.linspace(-lean_max_rad, lean_max_rad, samples),
                                 np.linspace(-lean_max_rad, lean_max_rad, samples))
    # A normal is drawn at (atan(nx / nz), atan(ny / nz)): its leans seen along y0 and along x0.
    normals = np.stack([np.tan(lean_x), np.tan(lean_y), np.ones_like(lean_x)], axis=-1).reshape(-1, 3)
    _, reaches = point_normal_reachability(np.tile(HOLE_M, (len(normals), 1)), normals, limits=limits,
                                           geometry=Geometry(model=model))
    reachable = np.array([r.reachable for r in reaches]).reshape(lean_x.shape)
    return lean_x, lean_y, reachable


def cone_share(model, limits=JointLimits(), samples=4000, seed=0):
    """Share of normals drawn uniformly (by solid angle) within the tilt-limit cone that the model reaches."""
    rng = np.random.default_rng(seed)
    cos_lean = rng.uniform(math.cos(limits.tilt_max_rad), 1.0, samples)
    towards = rng.uniform(-math.pi, math.pi, samples)
    sin_lean = np.sqrt(1.0 - cos_lean ** 2)
    normals = np.column_stack([sin_lean * np.cos(towards), sin_lean * np.sin(towards), cos_lean])
    _, reaches = point_normal_reachability(np.tile(HOLE_M, (samples, 1)), normals, limits=limits,
                                           geometry=Geometry(model=model))
    return sum(r.reachable for r in reaches) / samples


def _lean_rad(lean_x, lean_y):
    return np.arccos(1.0 / np.sqrt(1.0 + np.tan(lean_x) ** 2 + np.tan(lean_y) ** 2))


def _plot(path, results, tilt_max_rad):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(5.2 * len(results), 4.8), sharey=True)
    circle = np.linspace(0, 2 * math.pi, 200)
    for ax, (model, (lean_x, lean_y, reachable)) in zip(axes, results.items()):
        deg_x, deg_y = np.degrees(lean_x), np.degrees(lean_y)
        ax.contourf(deg_x, deg_y, reachable.astype(float), levels=[0.5, 1.5], colors=['tab:green'], alpha=0.5)
        if model == 'thesis_table_4_1':  # a line of zero width: draw it
            row = reachable[len(reachable) // 2]
            ax.plot(deg_x[0][row], np.zeros(row.sum()), color='tab:green', linewidth=4)
        limit = math.degrees(tilt_max_rad)
        ax.plot(limit * np.cos(circle), limit * np.sin(circle), 'k--', linewidth=1,
                label=f'normals leaning up to {limit:g} deg')
        ax.set_title(f'{model}: reachable normals (green)')
        ax.set_xlabel('lean of the normal towards x0 (deg)')
        ax.set_aspect('equal')
        ax.grid(True, alpha=0.3)
        ax.legend(loc='lower right', fontsize=8)
    axes[0].set_ylabel('lean of the normal towards y0 (deg)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _parse(argv):
    parser = program_parser('acme-reachable-normals', 'acme_kinematics', __doc__.split('\n\n')[0],
                            {0: 'done', 2: 'bad arguments', EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--plot', metavar='PATH', help='write the figure (PNG) here')
    parser.add_argument('--lean-max-deg', type=float, default=16.0, help='largest lean sampled (default 16)')
    args = parser.parse_args(argv)
    if not 0.0 < args.lean_max_deg < 80.0:
        parser.error(f'--lean-max-deg in (0, 80) expected, got {args.lean_max_deg}')
    return args



@exits_quietly_on_closed_pipe
def main(argv=None):
    """Print the reachable share of the tilt-limit cone per model; optionally plot."""
    args = _parse(argv)
    limits = JointLimits()
    results = {model: reachable_normals(model, math.radians(args.lean_max_deg), limits) for model in KINEMATIC_MODELS}
    for model, (lean_x, lean_y, reachable) in results.items():
        middle = len(lean_x) // 2  # the grid's row lean_y = 0 and column lean_x = 0 (odd sample count)
        along_x = np.abs(lean_x[middle][reachable[middle]]).max(initial=0.0)
        along_y = np.abs(lean_y[:, middle][reachable[:, middle]]).max(initial=0.0)
        print(f'{model:17s} reaches {100 * cone_share(model, limits):5.1f} % of the normals '
              f'leaning up to {math.degrees(limits.tilt_max_rad):g} deg; largest lean along x0 '
              f'{math.degrees(along_x):.1f} deg, along y0 {math.degrees(along_y):.1f} deg, '
              f'any direction {math.degrees(_lean_rad(lean_x, lean_y)[reachable].max()):.1f} deg')
    if args.plot:
        _plot(args.plot, results, limits.tilt_max_rad)
        print(f'figure written to {args.plot}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
