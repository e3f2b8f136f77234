"""Benchmark: do the AVC figures hold beyond the nominal plant and the nominal sensor?

Every controller is designed on the nominal model (the feedforward's schedule, a stability check, over the whole set;
the thesis P+P per case searched on the nominal model as ``acme-avc-compare`` does) and then run,
unchanged and told nothing, on:

1. every plant of the set (acme_avc.plant_set: workspace corners, tilts, stiffness +-10 %, the
   Appendix C stiffnesses, damping x0.5 / x3, casing +-20 %, a worst combination): the three cases,
   each controller's nominal and worst reduction, and whether it stayed within the limits;
2. the nominal plant with accelerometer offsets of +-0.5 m/s^2 (drifting 0.02 m/s^2 per s) and
   gravity along the damper axis from 10 deg of tilt (+-1.70 m/s^2);
3. drilling profiles not used in tuning (other speeds, harmonics up to the 5th, twice the cutting
   noise);
4. the 45 N sine swept 55-90 Hz in 1 % steps, no frequency told, on the plants that move the X
   mode across the sweep (stiffness +-10 %, Appendix C, the soft combination, casing +-20 %):
   the velocity feedback with the feedforward (the nominal plant's sweep is acme-avc-compare's).

Prints the tables and ends with ONE JSON line.

    .venv/bin/python benchmarks/bench_avc_robustness.py [--no-drilling] [--no-sweep]
"""
import argparse
from dataclasses import replace
import json
import time

from acme_avc.actuator import damper_gravity_m_s2
from acme_avc.cases import held_out_drilling, reduction, thesis_cases
from acme_avc.closed_loop import simulate
from acme_avc.comparison import frequency_sweep, run_one, sweep_frequencies, tune_thesis
from acme_avc.controllers import ThesisController
from acme_avc.plant_set import plant_set
from acme_avc.settings import AvcSettings, build_controllers, build_plant
from acme_avc.tuning import prepare_cases

KINDS = ('thesis_pp', 'thesis_pp_tone_ff', 'velocity_fb', 'velocity_fb_tone_ff')
#: Column labels of the plant-set table.
LABELS = {'thesis_pp': 'P+P', 'thesis_pp_per_case': 'P+P/case', 'thesis_pp_tone_ff': 'P+P+ff', 'velocity_fb': 'vfb',
          'velocity_fb_tone_ff': 'vfb+ff'}
#: Plants of the sweep (4.): those whose X mode (57.6 Hz nominal) moves: 54.3 to 60.4 Hz.
SWEEP_PLANTS = ('stiffness -10 %', 'stiffness +10 %', 'Appendix C stiffness', 'soft, light damping, heavy casing',
                'casing -20 %', 'casing +20 %')


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--no-drilling', action='store_true', help='step and sine only on the plant set (faster)')
    parser.add_argument('--no-sweep', action='store_true', help='skip the sine sweep on the plants that move the X mode')
    args = parser.parse_args()
    started = time.perf_counter()
    settings = AvcSettings.from_flat()
    nominal = build_plant(settings)
    controllers = build_controllers(settings, nominal, kinds=KINDS)
    cases = [c for c in thesis_cases() if not (args.no_drilling and c.name == 'drilling')]
    per_case = {run.case.name: ThesisController(**tune_thesis(nominal, [run], settings.limits)[0].params)
                for run in prepare_cases(nominal, cases)}
    kinds = ('thesis_pp', 'thesis_pp_per_case') + KINDS[1:]
    figures = {'plant_set': {}, 'dc_path': {}, 'held_out_drilling': {},
               'thesis_pp_per_case_gains': {case: c.params() for case, c in per_case.items()}}

    print('1. plant set: reduction % per case (* = a limit broken); controllers designed on the nominal model')
    print('   P+P: thesis P+P, one gain set; P+P/case: searched per case; P+P+ff: with the tone feedforward; '
          'vfb: velocity feedback; vfb+ff: with the tone feedforward')
    print(f'{"plant":<34}' + ''.join(f'{LABELS[k] + "/" + c.name[:5]:>15}' for k in kinds for c in cases))
    table = figures['plant_set']
    for name, plant in plant_set(settings.dt_s):
        runs = prepare_cases(plant, cases)
        row = {}
        for kind in kinds:
            for run in runs:
                controller = per_case[run.case.name] if kind == 'thesis_pp_per_case' else controllers[kind]
                outcome = run_one(plant, controller, run, settings)
                row[f'{kind}/{run.case.name}'] = (round(100 * outcome.reduction, 1), outcome.within_limits(settings.limits))
        table[name] = row
        print(f'{name:<34}' + ''.join(f'{v:>14.1f}{" " if ok else "*"}' for v, ok in row.values()), flush=True)
    summary = {}
    for key in next(iter(table.values())):
        values = [row[key] for row in table.values()]
        worst_name = min(table, key=lambda n: table[n][key][0])
        summary[key] = {'nominal': table['nominal'][key][0], 'worst': table[worst_name][key][0],
                        'worst_plant': worst_name, 'all_within_limits': all(ok for _, ok in values)}
    figures['plant_set_summary'] = summary
    print('\nnominal / worst over the set (all within the limits?)')
    for key, s in summary.items():
        print(f'  {key:<34} {s["nominal"]:6.1f} / {s["worst"]:6.1f} %  ({s["worst_plant"]}; '
              f'{"within the limits everywhere" if s["all_within_limits"] else "A LIMIT BROKEN somewhere"})')

    tilt_q = [0.076, 0.0275, 0.2395, 0.1745329, 0.0]
    gravity = damper_gravity_m_s2(tilt_q)
    print(f'\n2. DC path, nominal plant: accelerometer offset (drift 0.02 m/s^2/s) and gravity along the axis '
          f'(10 deg tilt: {gravity:.2f} m/s^2); reduction % and largest stroke mm')
    runs = prepare_cases(nominal, thesis_cases())
    for offset, g in ((0.0, 0.0), (0.5, gravity), (-0.5, -gravity), (0.5, -gravity), (-0.5, gravity)):
        sensors = replace(settings.sensors, accel_offset_m_s2=offset, accel_drift_m_s2_per_s=0.02 if offset else 0.0)
        cells = {}
        for kind in ('thesis_pp', 'velocity_fb_tone_ff'):
            for run in runs:
                result = simulate(nominal, controllers[kind], run.load_n, settings.limits, sensors, gravity_axis_m_s2=g)
                red = reduction(run.t_s, result.accel_x_m_s2, run.accel_uncontrolled_m_s2, run.case.onset_s)
                cells[f'{kind}/{run.case.name}'] = (round(100 * red, 1), round(1e3 * abs(result.stroke_m).max(), 2),
                                                     not result.at_stop.any())
        figures['dc_path'][f'offset {offset:+.1f}, gravity {g:+.2f}'] = cells
        print(f'  offset {offset:+.1f} m/s^2, gravity {g:+.2f} m/s^2: ' + ', '.join(
            f'{k} {r:.1f} % ({s:.2f} mm{"" if ok else ", ON THE STOPS"})' for k, (r, s, ok) in cells.items()), flush=True)

    print('\n3. drilling profiles not used in tuning (harmonics 1-5, twice the cutting noise, other speeds)')
    for case in held_out_drilling():
        run = prepare_cases(nominal, [case])[0]
        cells = {kind: run_one(nominal, controllers[kind], run, settings) for kind in KINDS}
        if 'drilling' in per_case:  # the P+P searched on the tuning profile, run on one it never saw
            cells['thesis_pp_per_case'] = run_one(nominal, per_case['drilling'], run, settings)
        figures['held_out_drilling'][case.title] = {k: (round(100 * o.reduction, 1), o.within_limits(settings.limits))
                                                    for k, o in cells.items()}
        print(f'  {case.title}: ' + ', '.join(f'{k} {100 * o.reduction:.1f} %{"" if o.within_limits(settings.limits) else "*"}'
                                            for k, o in cells.items()), flush=True)
    if not args.no_sweep:
        sweep_set(settings, controllers['velocity_fb_tone_ff'], figures)
    figures['wall_s'] = round(time.perf_counter() - started, 1)
    print(f'({figures["wall_s"]} s)')
    print(json.dumps(figures))


def sweep_set(settings, controller, figures):
    """4.: the 45 N sine sweep, no frequency told, on each plant of SWEEP_PLANTS."""
    frequencies = sweep_frequencies()
    names = list(SWEEP_PLANTS)
    print('\n4. 45 N sine swept 55-90 Hz in 1 % steps, no frequency told, velocity fb + feedforward designed on the '
          'nominal model (reduction %, * = a limit broken)')
    print(f'{"f [Hz]":>8}' + ''.join(f'{name[:20]:>22}' for name in names), flush=True)
    columns = {name: frequency_sweep(plant, {'vfb_ff': controller}, settings, frequencies)
               for name, plant in plant_set(settings.dt_s, names)}
    for i, frequency in enumerate(frequencies):
        print(f'{frequency:8.2f}' + ''.join(f'{100 * columns[n][i]["vfb_ff"]:>20.1f}%{" " if columns[n][i]["vfb_ff_ok"] else "*"}'
                                          for n in names))
    summary = {}
    for name in names:
        rows = columns[name]
        worst = min(rows, key=lambda row: row['vfb_ff'])
        summary[name] = {'worst_pct': round(100 * worst['vfb_ff'], 1), 'worst_hz': round(worst['frequency_hz'], 2),
                         'below_40': [round(row['frequency_hz'], 2) for row in rows if row['vfb_ff'] < 0.4],
                         'worse_than_off': sum(row['vfb_ff'] < 0.0 for row in rows),
                         'limits_broken': sum(not row['vfb_ff_ok'] for row in rows)}
        s = summary[name]
        print(f'  {name:<34} worst {s["worst_pct"]:5.1f} % at {s["worst_hz"]:.2f} Hz; below 40 % at '
              f'{len(s["below_40"])} of {len(rows)} frequencies ({", ".join(f"{f:.2f}" for f in s["below_40"]) or "none"}); '
              f'worse than the coil off at {s["worse_than_off"]}; limits broken at {s["limits_broken"]}')
    figures['sweep_plant_set'] = {'frequencies_hz': [round(f, 2) for f in frequencies],
                                  'reduction_pct': {n: [round(100 * row['vfb_ff'], 1) for row in columns[n]] for n in names},
                                  'summary': summary}


if __name__ == '__main__':
    main()
