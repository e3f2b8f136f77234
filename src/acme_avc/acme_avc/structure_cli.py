"""``acme-structure``: the verifications of thesis 4.4.2 on ACME's structural model, with plots.

Prints the modes, the FRF resonances per axis against the thesis, the quasi-static stiffness and
linearity, the X joint sensitivity, the 6 N step spectrum with each thesis peak explained, and the
Newton-Euler efforts of moves at the speed limits against Table 3-4; ends with ONE JSON line of the
figures. Writes PNGs ``structure_*.png`` to ``--out`` (default ``runs/structure``). Exit status 1
if a thesis check fails (a resonance beyond +-10 %, a quasi-static stiffness beyond 5 %, an effort
beyond its limit).
"""
import json
import math
import os
import sys

import numpy as np

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

import acme_kinematics as ak

from .structure import StructuralModel, StructureParams
from .structure import newton_euler as ne
from .structure import verification as vf

PLOT_NAMES = ('structure_bode.png', 'structure_quasi_static.png', 'structure_sensitivity.png',
              'structure_step_fft.png')


def _parse(argv):
    parser = program_parser('acme-structure', 'acme_avc', __doc__.split('\n\n')[0],
                            {0: 'every thesis check passed', 1: 'a thesis check failed', 2: 'bad parameters or file',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--out', default=os.path.join('runs', 'structure'), help='directory for the PNGs')
    parser.add_argument('--config', help='params file with a "structure: ros__parameters:" block '
                        '(default: structure.yaml found as every ACME program finds its config, '
                        'else the thesis values)')
    parser.add_argument('--q', type=float, nargs=5, metavar=('D1', 'LA', 'LB', 'TH4', 'TH5'),
                        help='joint vector in m and rad (default: acme_kinematics.HOME_Q)')
    parser.add_argument('--extra-nose-mass-kg', type=float, default=0.0, help='point mass at the nose, kg')
    parser.add_argument('--no-plots', action='store_true', help='print the figures only')
    return parser.parse_args(argv)


def _load_params(path):
    """(StructureParams, where they came from): ``path``, else the project's structure.yaml, else the thesis."""
    if path is None:
        from acme_common.config_files import find_config

        try:
            path = str(find_config('structure.yaml'))
        except FileNotFoundError:
            return StructureParams(), 'the thesis defaults (no structure.yaml found)'
    return StructureParams.from_yaml(path), path


def _load_geometry():
    """The kinematic model of config/kinematics.yaml (found as every ACME program finds it), else Table 4-1."""
    try:
        return ak.load_config().geometry
    except FileNotFoundError:
        return ak.Geometry()


def _section(title):
    print(f'\n== {title}')


def _modes(model):
    _section('Modes (undamped), nose participation in the static compliance x / y / z')
    for m in vf.describe_modes(model):
        share = ' / '.join(f'{100 * p:4.1f}' for p in m.nose_participation)
        print(f'  {m.index}: {m.frequency_hz:7.2f} Hz  [{share}] %  {m.description}')


def _resonances(model):
    _section('FRF resonances of the nose (driving point, 0.1-300 Hz) vs thesis 4.4.2, tolerance +-10 %')
    matches = vf.resonance_check(model)
    for axis in vf.THESIS_RESONANCES_HZ:
        peaks = ', '.join(f'{f:.2f}' for f in model.resonances_hz(axis))
        print(f'  {axis}: model peaks {peaks} Hz')
    for r in matches:
        print(f'    thesis {r.axis} {r.thesis_hz:6.1f} Hz -> model {r.model_hz:7.2f} Hz ({r.error_pct:+5.1f} %) '
              f'{"ok" if r.within else "OUTSIDE +-10 %"}')
    return matches


def _quasi_static(model):
    _section('Quasi-static ramp 1 N/s to 100 N at the nose: stiffness by regression vs Table 4-3 by hand '
             '(joint in series with the four cups; z: four cups), tolerance 5 %')
    results = {axis: vf.quasi_static(model, axis) for axis in 'xyz'}
    for axis, r in results.items():
        print(f'  {axis}: fitted {r.fit.stiffness_n_m:11.4e} N/m, Table 4-3 {r.series_stiffness_n_m:11.4e} N/m '
              f'({r.stiffness_error_pct:+.2f} %, {"ok" if abs(r.stiffness_error_pct) <= 5.0 else "BEYOND 5 %"}), '
              f'model static {r.static_stiffness_n_m:11.4e} N/m ({r.simulation_error_pct:+.1e} %); '
              f'linearity deviation {r.fit.max_deviation_pct:.4f} %; peak vibration {r.peak_acceleration_m_s2:.2e} m/s^2')
    dynamic = vf.ramp_response(model, 'x', 100.0, 100.0)
    print(f'  for contrast, 100 N/s along x: linearity deviation {dynamic.fit.max_deviation_pct:.2f} %, '
          f'peak vibration {dynamic.peak_acceleration_m_s2:.3f} m/s^2')
    return results, dynamic


def _sensitivity(args, params):
    _section('Sensitivity: X carriage joint stiffness +-20 %, damping 0 / +100 %, 100 N/s ramp to 50 N along x')
    cases = vf.sensitivity(args.q, params)
    for c in cases:
        peaks = ', '.join(f'{f:.1f}' for f in c.resonances_x_hz)
        settle = 'not within the hold' if math.isinf(c.settling_s) else f'{c.settling_s:.2f} s'
        print(f'  {c.label:18s}: x peaks {peaks} Hz; static {c.ramp.fit.stiffness_n_m:.4e} N/m; '
              f'vibration {1e6 * c.vibration_m:.3f} um, {c.vibration_m_s2:.4f} m/s^2; settles (10 %) in {settle}')
    return cases


def _step(model):
    _section('6 N step on x, y and z at t = 3 s, 1 kHz, spectrum of the nose acceleration after it')
    spectrum = vf.step_fft(model)
    peaks = ', '.join(f'{f:.2f} ({db:.0f} dB)' for f, db in zip(spectrum.peaks_hz, spectrum.peak_levels_db))
    print(f'  model peaks: {peaks}')
    print('  thesis Figure 4-24 peaks, each the nearest mode of the model that shows at the nose:')
    pairs = vf.explain_step_peaks(model)
    for f, mode, err in pairs:
        print(f'    {f:7.2f} Hz is mode {mode.index} ({mode.frequency_hz:.2f} Hz, thesis {err:+.1f} %): {mode.description}')
    return spectrum, pairs


def _newton_euler(params, geometry):
    _section('Newton-Euler (rigid) efforts of moves at the speed limits, gravity towards the panel, vs Table 3-4')
    low, high = ak.JointLimits().bounds()
    corner_lo = np.array([high[0], *ak.xy_to_motors(low[1], low[2]), -high[3], -high[4]])
    corner_hi = np.array([high[0], *ak.xy_to_motors(high[1], high[2]), high[3], high[4]])
    xy_speed_m_s, tilt_speed_rad_s, z_speed_m_s = 3.7 / 60.0, 5.5 * 2 * math.pi / 60.0, 0.010
    # Minimum jerk peaks at 1.875 x the mean speed: durations that meet each speed limit.
    xy_s = 1.875 * max(high[1] - low[1], high[2] - low[2]) / xy_speed_m_s
    tilt_s = 1.875 * (high[3] - low[3]) / tilt_speed_rad_s
    z_s = 1.875 * (high[0] - low[0]) / z_speed_m_s
    corner_s = max(xy_s, tilt_s)
    fast_s = 0.5
    # (label, start, end, duration, whether it is within the speed limits and so must meet Table 3-4)
    moves = (
        ('X-Y corner to corner, tilts -10 to +10 deg', corner_lo, corner_hi, corner_s, True),
        (f'the same in {fast_s} s ({corner_s / fast_s:.0f}x the speed limits)', corner_lo, corner_hi, fast_s, False),
        ('Z full stroke', np.array([high[0], *ak.HOME_Q[1:]]), np.array([low[0], *ak.HOME_Q[1:]]), z_s, True),
    )
    checks, binding = {}, []
    for label, q0, q1, duration, within_speed in moves:
        t, q, qd, qdd = ne.minimum_jerk(q0, q1, duration, 0.01)
        efforts = ne.inverse_dynamics(q, qd, qdd, params, geometry=geometry)
        check = efforts.check_limits()
        checks[label] = check
        if within_speed:
            binding.append(check)
        print(f'  {label} ({duration:.2f} s): {check}; Z force {efforts.z_force_n.min():.1f}..'
              f'{efforts.z_force_n.max():.1f} N; motor A/B peak {np.abs(efforts.motor_a_force_n).max():.2f} / '
              f'{np.abs(efforts.motor_b_force_n).max():.2f} N')
    drilling = ne.inverse_dynamics(ak.HOME_Q, np.zeros(5), np.zeros(5), params, nose_force_n=(45.0, 0.0, 700.0),
                                   geometry=geometry)
    check = drilling.check_limits()
    checks['holding 45 N X + 700 N Z at the nose'] = check
    binding.append(check)
    print(f'  holding 45 N X + 700 N Z at the nose (static): {check}; Z actuators {drilling.z_force_n[0]:.1f} N')
    return checks, binding


def _plots(out, model, quasi, dynamic, cases, spectrum):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(out, exist_ok=True)
    paths = []
    # Bode per axis with the thesis' peaks.
    freqs = np.geomspace(0.1, 300.0, 4000)
    H = model.frf(freqs)
    fig, axes = plt.subplots(2, 3, figsize=(14, 7), sharex=True)
    for j, axis in enumerate('xyz'):
        h = H[:, j, j]
        axes[0, j].loglog(freqs, np.abs(h), label='model')
        axes[1, j].semilogx(freqs, np.degrees(np.unwrap(np.angle(h))))
        for k, f in enumerate(vf.THESIS_RESONANCES_HZ[axis]):
            axes[0, j].axvline(f, color='tab:red', ls='--', lw=1, label='thesis peak' if k == 0 else None)
        for f in model.resonances_hz(axis):
            axes[0, j].annotate(f'{f:.1f} Hz', (f, np.abs(model.frf([f])[0, j, j])), fontsize=8,
                                xytext=(3, 3), textcoords='offset points')
        axes[0, j].set_title(f'{axis.upper()}: nose displacement / force along {axis}')
        axes[0, j].set_ylabel('|H| [m/N]')
        axes[1, j].set_ylabel('phase [deg]')
        axes[1, j].set_xlabel('frequency [Hz]')
        axes[0, j].legend(fontsize=8)
        for a in axes[:, j]:
            a.grid(True, which='both', alpha=0.3)
    fig.suptitle('ACME structural model: driving-point FRF at the nose (thesis Figure 4-17 peaks dashed)')
    fig.tight_layout()
    paths.append(os.path.join(out, PLOT_NAMES[0]))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for axis, r in quasi.items():
        i = 'xyz'.index(axis)
        every = slice(None, None, 20)     # 1e5 samples per ramp: a twentieth draws the same picture
        axes[0].plot(1e6 * r.outputs[every, i], r.force_n[every], label=f'{axis}: {r.fit.stiffness_n_m:.3e} N/m')
        magnitude = np.linalg.norm(r.outputs[:, 6:9], axis=1)
        blocks = len(magnitude) // 20
        # Largest value per block of 20 samples: the envelope, without aliasing the ringing.
        envelope = magnitude[:20 * blocks].reshape(blocks, 20).max(axis=1)
        axes[2].semilogy(r.t_s[:20 * blocks:20], envelope + 1e-12, label=axis)
    axes[0].set_xlabel('nose displacement [um]')
    axes[0].set_ylabel('force [N]')
    axes[0].set_title('quasi-static 1 N/s')
    axes[0].legend(fontsize=8)
    axes[1].plot(1e6 * dynamic.outputs[:, 0], dynamic.force_n, label='100 N/s')
    axes[1].plot(1e6 * quasi['x'].outputs[::20, 0], quasi['x'].force_n[::20], '--', label='1 N/s')
    axes[1].set_xlabel('nose x displacement [um]')
    axes[1].set_title('x: dynamic vs quasi-static')
    axes[1].legend(fontsize=8)
    axes[2].set_xlabel('time [s]')
    axes[2].set_ylabel('|a| [m/s^2]')
    axes[2].set_title('vibration during the 1 N/s ramp')
    axes[2].legend(fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out, PLOT_NAMES[1]))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 2, figsize=(12, 7))
    for row, subset in enumerate((cases[:3], [cases[0]] + cases[3:])):
        for c in subset:
            axes[row, 0].plot(c.ramp.t_s, c.ramp.outputs[:, 6], lw=0.8, label=c.label)
            axes[row, 1].plot(1e6 * c.ramp.outputs[:, 0], c.ramp.force_n, lw=0.8, label=c.label)
        axes[row, 0].set_ylabel('nose ax [m/s^2]')
        axes[row, 1].set_ylabel('force [N]')
        axes[row, 0].set_xlim(0.0, 2.5)
        for a in axes[row]:
            a.legend(fontsize=8)
            a.grid(True, alpha=0.3)
    axes[1, 0].set_xlabel('time [s]')
    axes[1, 1].set_xlabel('nose x displacement [um]')
    fig.suptitle('X carriage joint sensitivity, 100 N/s ramp to 50 N along x (thesis Figures 4-21, 4-22)')
    fig.tight_layout()
    paths.append(os.path.join(out, PLOT_NAMES[2]))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(14, 4.5))
    for i, axis in enumerate('xyz'):
        axes[0].plot(spectrum.t_s, spectrum.outputs[:, 6 + i], lw=0.6, label=f'a{axis}')
        axes[1].semilogy(spectrum.frequencies_hz, spectrum.amplitude[:, i] + 1e-12, lw=0.8, label=f'a{axis}')
    for k, f in enumerate(vf.THESIS_STEP_PEAKS_HZ):
        axes[1].axvline(f, color='tab:red', ls='--', lw=1, label='thesis Figure 4-24' if k == 0 else None)
    axes[0].set_xlim(2.9, 4.0)
    axes[0].set_xlabel('time [s]')
    axes[0].set_ylabel('nose acceleration [m/s^2]')
    axes[0].set_title('6 N step on all axes at 3 s')
    axes[1].set_xlim(0, 300)
    axes[1].set_ylim(1e-7, None)
    axes[1].set_xlabel('frequency [Hz]')
    axes[1].set_ylabel('amplitude [m/s^2]')
    axes[1].set_title('spectrum after the step (Hann)')
    for a in axes:
        a.legend(fontsize=8)
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out, PLOT_NAMES[3]))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Run the 4.4.2 verifications; returns the exit status."""
    args = _parse(argv)
    try:
        params, source = _load_params(args.config)
        geometry = _load_geometry()
        model = StructuralModel(args.q, extra_nose_mass_kg=args.extra_nose_mass_kg, params=params, geometry=geometry)
    except (OSError, ValueError) as error:
        print(f'acme-structure: {error}', file=sys.stderr)
        return 2
    print(f'ACME structural model at q = {np.round(model.q, 4).tolist()} (m, rad), nose at '
          f'{np.round(model.nose_m, 4).tolist()} m, extra nose mass {model.extra_nose_mass_kg} kg; '
          f'{len(model.mass_matrix)} DoF, {2 * len(model.mass_matrix)} states; parameters from {source}; '
          f'kinematic model {geometry.model}')
    _modes(model)
    matches = _resonances(model)
    quasi, dynamic = _quasi_static(model)
    cases = _sensitivity(args, params)
    spectrum, pairs = _step(model)
    checks, binding_checks = _newton_euler(params, geometry)
    paths = [] if args.no_plots else _plots(args.out, model, quasi, dynamic, cases, spectrum)
    for path in paths:
        print(f'wrote {path}')
    ok = (all(r.within for r in matches) and all(abs(r.stiffness_error_pct) <= 5.0 for r in quasi.values())
          and all(c.within_limits for c in binding_checks))
    figures = {
        'modes_hz': [round(m.frequency_hz, 3) for m in vf.describe_modes(model)],
        'resonances_hz': {axis: [round(f, 3) for f in model.resonances_hz(axis)] for axis in 'xyz'},
        'thesis_resonance_errors_pct': {f'{r.axis}_{r.thesis_hz:g}': round(r.error_pct, 2) for r in matches},
        'quasi_static_stiffness_n_m': {a: round(r.fit.stiffness_n_m, 1) for a, r in quasi.items()},
        'quasi_static_stiffness_error_pct': {a: round(r.stiffness_error_pct, 6) for a, r in quasi.items()},
        'quasi_static_linearity_deviation_pct': {a: round(r.fit.max_deviation_pct, 5) for a, r in quasi.items()},
        'quasi_static_peak_vibration_m_s2': {a: float(f'{r.peak_acceleration_m_s2:.3e}') for a, r in quasi.items()},
        'sensitivity_x_vibration_um': {c.label: round(1e6 * c.vibration_m, 4) for c in cases},
        'sensitivity_x_settling_s': {c.label: (None if math.isinf(c.settling_s) else round(c.settling_s, 3))
                                     for c in cases},
        'step_fft_peaks_hz': [round(f, 2) for f in spectrum.peaks_hz],
        'thesis_step_peak_to_mode': {f'{f:g}': [m.index, round(m.frequency_hz, 2), round(e, 1)] for f, m, e in pairs},
        'newton_euler_xy_peak_n': {label: round(c.xy_peak_n, 3) for label, c in checks.items()},
        'newton_euler_tilt_peak_n_m': {label: round(c.tilt_peak_n_m, 4) for label, c in checks.items()},
        'plots': paths,
        'all_checks_pass': ok,
    }
    print(f'\n{"all thesis checks pass" if ok else "SOME THESIS CHECKS FAIL"}')
    print(json.dumps(figures))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
