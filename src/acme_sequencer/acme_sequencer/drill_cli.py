"""`acme-drill --poses FILE [--panel SERIAL]`: drill a panel with a program, show the progress, report it.

``--poses`` is a poses file (mm/deg), or with ``--placement PLACEMENT.yaml`` a CAD hole list (points
and normals in the part's frame, :mod:`acme_sequencer.cad`) turned into poses by the kinematic model.

(The same program is ``ros2 run acme_sequencer drill --poses FILE`` on a ROS install.)

A poses file is a *program*; each panel drilled with it is a *job* with its own id and journal:
``--panel SN-0042`` names the job ``<program>--SN-0042``; without ``--panel`` every run is a new job
(``<program>--<UTC time>``). ``--resume`` continues the last unfinished job of the program (or the
one ``--panel`` names), showing what was drilled and asking (``--yes`` answers). A finished job is
never reused. An UNCONFIRMED hole is decided by ``acme-drill resolve JOB HOLE --as
drilled|redrill|skip`` (journalled with time and who), never by editing the program.

- ``--dry-run`` validates the file, checks every pose against the joint limits with the kinematics
  core, reads the journal of the job (read-only) and prints the planned order and the estimated cycle
  time: no graph needed, nothing moves. For a CAD hole list it also prints the planned normality
  error per hole and which holes each kinematic model can reach.
- Otherwise the job goes to ``<namespace>/drill_sequence``; a progress bar shows the hole, phase and
  clamp force; the operator is asked to confirm placement on the terminal (``--yes``: the goal says
  placement is already confirmed, e.g. by the cell; without ``--yes`` and without a terminal the
  command refuses to start: a closed stdin never confirms anything); Ctrl-C cancels safely (drill off, Z retracted, the hole
  journalled) and a second Ctrl-C leaves at once. At the end: a per-hole table, a run report
  (``<report-dir>/<job>-<time>-holes.csv``, ``-trace.csv``, ``-trace.png``; default ``runs/``).

Exit status: see ``DRILL_EXIT_CODES`` (listed by ``--help``). The client library is
:mod:`acme_sequencer.drill_client`, the job naming :mod:`acme_sequencer.job_naming`.
"""
import argparse
import math
import signal
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import acme_kinematics as ak
from acme_common.cli import exits_quietly_on_closed_pipe, program_parser

from .cad import load_cad_holes, load_placement
from .drill_client import DRILL_EXIT_CODES, EXIT_CANCELLED, EXIT_INPUT, EXIT_NO_SEQUENCER, EXIT_OK, DrillClient
from .job_naming import job_id_for, last_unfinished_job, operator_name, program_name
from .job_start import check_new_job
from .journal import RESOLUTIONS, HoleJournal, JournalError
from .poses import PosesFileError, format_number, load_poses, program_hash
from .report import format_hole_table, mean_hole_cycle_s, phase_breakdown, write_report
from .sequence import HOLE_PHASES_IN_ORDER, Outcome
from .settings import RETRACT_MODES, configured_settings
from .validation import JobRequest, JobValidationError, MachineLimits, planned_normality_error, validate_job

__all__ = ['main', 'dry_run', 'print_model_reach', 'run_with_progress', 'finish_run', 'print_summary',
           'resolve_main']

THESIS_CYCLE_S = 12.0


def dry_run(holes, settings, job_id, request=JobRequest(), limits=None, out=None, resume=False):
    """Validate and plan a job without ROS (the checks of a live run): prints the order and the estimate.

    Returns an exit status.
    """
    out = out or sys.stdout
    limits = limits or MachineLimits.from_config()
    journal = HoleJournal(settings.journal_dir, job_id)
    try:
        journal.check_goal(resume)
        validated = validate_job(holes, request, settings, limits, journal.resume_decisions)
    except (JobValidationError, JournalError) as error:
        print(f'refused: {error}', file=out)
        return EXIT_INPUT
    plan, process = validated.plan, validated.process
    estimate = plan.estimate
    print(f'job {job_id}: {len(holes)} holes, {len(plan.order)} to drill '
          f'(journal {journal.path}{"" if journal.path.exists() else ", none yet"})', file=out)
    print(f'clamp force threshold {process.clamp_force_threshold_n:g} N, drill time {process.drill_time_s:g} s, '
          f'retract {process.retract} ({format_number(process.retract_clearance_m * 1e3, 1)} mm above the panel)',
          file=out)
    for index in sorted(plan.preset):
        result = plan.preset[index]
        print(f'  {result.outcome.name:<11} {result.hole_id}: {result.reason}', file=out)
    with_normals = any(hole.normal is not None for hole in holes)
    # The planned normality error: tool axis of the pose against the CAD normal (a CAD hole list only).
    normality = f' {"normal deg":>10}' if with_normals else ''
    print(f'\n{"step":>4}  {"hole":<12} {"X mm":>8} {"Y mm":>8} {"Z mm":>8} {"A deg":>6} {"B deg":>6} '
          f'{"est. s":>7}{normality}', file=out)
    for step, (index, seconds) in enumerate(zip(plan.order, estimate.per_hole_s), 1):
        x, y, z, a, b = plan.holes[index].pose_m_rad
        mm = [format_number(v * 1e3) for v in (x, y, z)]
        deg = [format_number(math.degrees(v)) for v in (a, b)]
        if with_normals:
            normality = f' {math.degrees(planned_normality_error(holes[index], limits.geometry)):10.3f}'
        print(f'{step:>4}  {holes[index].hole_id:<12} {mm[0]:>8} {mm[1]:>8} {mm[2]:>8} {deg[0]:>6} {deg[1]:>6} '
              f'{seconds:7.2f}{normality}', file=out)
    if plan.order:
        per_hole = estimate.per_hole_s.mean()
        phases = ', '.join(f'{phase.value} {seconds:.2f} s' for phase, seconds in estimate.mean_by_phase_s().items())
        print(f'\nestimated cycle time {per_hole:.2f} s per hole (thesis: {THESIS_CYCLE_S:.0f} s): {phases}', file=out)
        print(f'estimated drilling time {estimate.total_s:.1f} s for {len(plan.order)} holes '
              f'(plus homing, placement and attachment)', file=out)
    return EXIT_OK


def print_model_reach(path, placement, settings, request, out=None):
    """Which holes of a CAD hole list each kinematic model can drill (the dry run's comparison)."""
    out = out or sys.stdout
    configured = MachineLimits.from_config()
    print('\nreach by kinematic model (config/kinematics.yaml kinematic_model chooses; '
          f'configured: {configured.geometry.model}):', file=out)
    for model in ak.KINEMATIC_MODELS:
        limits = MachineLimits(configured.joints, ak.Geometry(model=model), configured.bridge)
        holes = load_cad_holes(path, placement, limits.geometry, limits.joints)
        try:
            plan = validate_job(holes, replace(request, skip_unreachable=True), settings, limits).plan
        except JobValidationError as error:
            print(f'  {model:<17} refused: {error}', file=out)
            continue
        refused = [holes[i].hole_id for i in sorted(plan.preset)]
        errors = [planned_normality_error(holes[i], limits.geometry) for i in plan.order]
        worst = f', worst planned normality error {math.degrees(max(errors)):.3f} deg' if errors else ''
        print(f'  {model:<17} reaches {len(plan.order)} of {len(holes)} holes{worst}'
              + (f'; cannot drill {", ".join(refused)}' if refused else ''), file=out)


def _parse_args(argv):
    parser = program_parser('acme-drill', 'acme_sequencer', __doc__.split('\n\n')[0], DRILL_EXIT_CODES,
                            epilog='acme-drill resolve JOB HOLE --as drilled|redrill|skip decides an UNCONFIRMED hole '
                                   '(acme-drill resolve --help)')
    parser.add_argument('--poses', required=True, type=Path,
                        help='poses file (text "[id] X Y Z A B" in mm/deg, or CSV); with --placement a CAD hole '
                             'list (CSV [id,] x_mm,y_mm,z_mm,nx,ny,nz in the part frame)')
    parser.add_argument('--placement', type=Path,
                        help='placement of the part on ACME (YAML: translation_mm + rotation_rpy_deg, or three '
                             'reference_points): --poses is then a CAD hole list')
    parser.add_argument('--panel', help='the panel drilled (e.g. its serial number): job id <program>--<panel>')
    parser.add_argument('--resume', action='store_true',
                        help='continue the last unfinished job of this program (or of --panel), after showing it')
    parser.add_argument('--job-id', help='explicit job id (default: <program>--<panel>, or a new one per run)')
    parser.add_argument('--operator', default=None, help='who runs the job (default $ACME_OPERATOR or the login name)')
    parser.add_argument('--namespace', default='/acme', help='the ACME graph namespace (default /acme)')
    parser.add_argument('--yes', action='store_true',
                        help='placement already confirmed and --resume agreed (no prompt; needed without a terminal)')
    parser.add_argument('--dry-run', action='store_true', help='validate and plan only; no graph needed')
    parser.add_argument('--skip-unreachable', action='store_true', help='skip unreachable poses instead of refusing')
    parser.add_argument('--clamp-force', type=float, default=0.0, metavar='N',
                        help='clamp force threshold, N (default: the configured 700 N)')
    parser.add_argument('--drill-time', type=float, default=0.0, metavar='S',
                        help='drill time, s (default: the configured 5 s)')
    parser.add_argument('--retract', choices=RETRACT_MODES, default='',
                        help='Z height between holes: clearance (3 mm above the panel, the default in '
                             'config/sequencer.yaml), safe (25 mm: stringers, fixtures) or home')
    parser.add_argument('--allow-large', action='store_true',
                        help='accept a job above the configured hole count / estimated time caps')
    parser.add_argument('--settings', type=Path,
                        help='sequencer settings for --dry-run (default config/sequencer.yaml)')
    parser.add_argument('--report-dir', type=Path, default=Path('runs'), help='run report directory (default runs/)')
    parser.add_argument('--release', action='store_true', help='vacuum off after a finished job (cobot holds ACME)')
    parser.add_argument('--timeout', type=float, help='wall-clock limit, s: cancel the job when it passes')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar (logs only)')
    return parser.parse_args(argv)


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-drill`` (and of ``acme-drill resolve``)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ['resolve']:
        return resolve_main(argv[1:])
    args = _parse_args(argv)
    if not args.dry_run and not args.yes and not _interactive():
        print('acme-drill: no terminal to confirm placement on (stdin is not a terminal): give --yes when the cell '
              'confirms placement, or run from a terminal', file=sys.stderr)
        return EXIT_INPUT
    try:
        if args.placement:
            limits = MachineLimits.from_config()
            holes = load_cad_holes(args.poses, load_placement(args.placement), limits.geometry, limits.joints)
        else:
            holes = load_poses(args.poses)
        settings = configured_settings(args.settings)
        program = program_name(args.poses)
        job_id = args.job_id or (job_id_for(program, args.panel) if args.panel or not args.resume
                                 else last_unfinished_job(settings.journal_dir, program))
        if job_id is None:
            raise ValueError(f'--resume: no unfinished job of program {program!r} in {settings.journal_dir}')
        if not args.resume and not args.job_id:
            check_new_job(settings.journal_dir, program, args.panel)   # never a new job by accident
        identity = dict(resume=args.resume, program=program, program_hash=program_hash(args.poses.read_bytes()),
                        panel_id=args.panel or '', operator=args.operator or operator_name())
    except (PosesFileError, ValueError, OSError) as error:
        print(f'acme-drill: {error}', file=sys.stderr)
        return EXIT_INPUT
    if args.resume and not _agree_to_resume(settings.journal_dir, job_id, args.yes or args.dry_run):
        return EXIT_INPUT
    request = JobRequest(args.clamp_force, args.drill_time, args.retract, args.skip_unreachable, args.allow_large)
    if args.dry_run:
        status = dry_run(holes, settings, job_id, request, resume=args.resume)
        if args.placement:
            print_model_reach(args.poses, load_placement(args.placement), settings, request)
        return status
    return _run_live(args, holes, job_id, request, identity)


def _interactive():
    try:
        return sys.stdin is not None and sys.stdin.isatty()
    except (AttributeError, ValueError):
        return False


def _agree_to_resume(journal_dir, job_id, agreed):
    """Show what the job's journal holds and ask to continue it; True when agreed."""
    journal = HoleJournal(journal_dir, job_id)
    try:
        states = journal.summary()
    except JournalError as error:
        print(f'acme-drill: {error}', file=sys.stderr)
        return False
    runs = journal.job.runs
    first = runs[0] if runs else {}
    print(f'job {job_id}: program {first.get("program", "?")}, panel {first.get("panel_id") or "-"}, '
          f'{len(runs)} run(s), first by {first.get("operator") or "?"}', file=sys.stderr)
    for state, ids in sorted(states.items()):
        shown = ', '.join(ids[:10]) + (f' (and {len(ids) - 10} more)' if len(ids) > 10 else '')
        print(f'  {len(ids):>5} {state}: {shown}', file=sys.stderr)
    if states.get('UNCONFIRMED'):
        print(f'  UNCONFIRMED holes are not drilled again: decide each with acme-drill resolve {job_id} HOLE '
              f'--as drilled|redrill|skip', file=sys.stderr)
    if agreed:
        return True
    print(f'continue job {job_id}? [y/N] ', end='', file=sys.stderr, flush=True)
    answer = sys.stdin.readline()
    if answer.strip().lower() not in ('y', 'yes'):
        print('not resumed' + (' (stdin closed)' if not answer else ''), file=sys.stderr)
        return False
    return True


def resolve_main(argv):
    """``acme-drill resolve JOB HOLE --as drilled|redrill|skip``: decide an UNCONFIRMED hole (journalled)."""
    parser = argparse.ArgumentParser(prog='acme-drill resolve', description=resolve_main.__doc__.split(': ', 1)[1])
    parser.add_argument('job', help='job id (as acme-drill printed it)')
    parser.add_argument('hole', help='hole id')
    parser.add_argument('--as', dest='resolution', required=True, choices=RESOLUTIONS,
                        help='drilled: inspected and complete; redrill: drill it on the next --resume; skip: leave it')
    parser.add_argument('--operator', default=None, help='who decides (default $ACME_OPERATOR or the login name)')
    parser.add_argument('--note', default='', help='why (e.g. "bore gauged 4.82 mm")')
    parser.add_argument('--settings', type=Path, help='sequencer settings (journal_dir; default config/sequencer.yaml)')
    args = parser.parse_args(argv)
    try:
        journal = HoleJournal(configured_settings(args.settings).journal_dir, args.job)
        journal.acquire(f'acme-drill resolve (operator {args.operator or operator_name()})')
    except (ValueError, OSError) as error:
        print(f'acme-drill resolve: {error}', file=sys.stderr)
        return EXIT_INPUT
    try:
        record = journal.replay().get(args.hole)
        if record is None:
            raise JournalError(f'job {args.job!r} has no hole {args.hole!r} in its journal {journal.path}')
        if record.state != 'UNCONFIRMED':
            raise JournalError(f'hole {args.hole!r} of job {args.job!r} is {record.state}, not UNCONFIRMED: '
                               f'nothing to resolve')
        journal.hole_resolved(args.hole, args.resolution, args.operator or operator_name(), args.note)
    except (JournalError, OSError) as error:
        print(f'acme-drill resolve: {error}', file=sys.stderr)
        return EXIT_INPUT
    finally:
        journal.release()
    print(f'job {args.job}: hole {args.hole} resolved as {args.resolution} (journal {journal.path}); '
          f'continue the job with acme-drill --poses PROGRAM --resume --job-id {args.job}')
    return EXIT_OK


def _run_live(args, holes, job_id, request, identity):
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    rclpy.init(args=None, signal_handler_options=SignalHandlerOptions.NO)
    client = DrillClient(args.namespace)
    try:
        if not client.wait_for_sequencer(10.0):
            print(f'acme-drill: no sequencer at {client.namespace}/drill_sequence (start the graph, e.g. acme-cell, '
                  f'or check --namespace and ROS_DOMAIN_ID)', file=sys.stderr)
            return EXIT_NO_SEQUENCER
        print(f'job {job_id}', file=sys.stderr)
        run = run_with_progress(client, holes, job_id, prompt_operator=not args.yes, placement_confirmed=args.yes,
                                request=request, timeout_s=args.timeout, progress=not args.no_progress, **identity)
        if run is None:
            return EXIT_CANCELLED
        return finish_run(client, run, args.report_dir, release=args.release)
    finally:
        client.close()
        rclpy.try_shutdown()


def run_with_progress(client, holes, job_id, prompt_operator=True, progress=True, **goal_options):
    """Run a job with a progress bar, the placement prompt and safe Ctrl-C; None if left by a second Ctrl-C.

    ``goal_options`` go to :meth:`DrillClient.drill`.
    """
    from tqdm import tqdm

    # A bar only on a terminal: in a log or a pipe its carriage-return frames would be noise.
    show_bar = progress and sys.stdout.isatty()
    bar = tqdm(total=len(holes), unit='hole', disable=not show_bar, dynamic_ncols=True)
    state = {'finished': set(), 'prompted': False}

    def on_feedback(feedback):
        if feedback.last_result.id and feedback.last_result.id not in state['finished']:
            state['finished'].add(feedback.last_result.id)
            bar.update(1)
            if progress and not show_bar:
                print(f'hole {len(state["finished"])}/{len(holes)} {feedback.last_result.id}: '
                      f'{Outcome(feedback.last_result.outcome).name}, ~{feedback.remaining_estimate:.0f} s left',
                      flush=True)
        bar.set_postfix_str(f'hole {feedback.hole_id or "-"} | {feedback.phase} | {feedback.clamp_force:6.0f} N | '
                            f'~{feedback.remaining_estimate:.0f} s left', refresh=True)
        if feedback.phase == 'awaiting_placement' and prompt_operator and not state['prompted']:
            state['prompted'] = True
            threading.Thread(target=prompt, args=(feedback.message,), daemon=True).start()
        elif feedback.phase != 'awaiting_placement':
            state['prompted'] = False

    def prompt(message):
        bar.write(f'\n>>> {message}')
        bar.write('>>> press Enter once ACME is placed on the panel (Ctrl-C cancels)')
        try:
            line = sys.stdin.readline()
        except (OSError, ValueError):
            line = ''
        if not line:
            # End of file is no confirmation: nobody looked at the panel.
            bar.write('stdin closed: placement NOT confirmed; cancelling the job')
            client.cancel()
            return
        _, reply = client.confirm_placement()
        bar.write(f'placement: {reply}')

    interrupts = []

    def on_sigint(signum, frame):
        interrupts.append(time.monotonic())
        if len(interrupts) == 1:
            bar.write('cancelling: the sequencer turns the drill off, retracts Z and records the hole '
                      '(Ctrl-C again to leave at once)')
            client.cancel()
        else:
            bar.write('leaving without waiting for the sequencer to confirm the cancel')
            raise KeyboardInterrupt

    client.on_feedback = on_feedback
    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        return client.drill(holes, job_id, **goal_options)
    except KeyboardInterrupt:
        return None
    finally:
        signal.signal(signal.SIGINT, previous)
        client.on_feedback = None
        bar.close()


def finish_run(client, run, report_dir, release=False, out=sys.stdout):
    """Print the table and summary, write the run report, release if asked; returns the exit status."""
    if run.rejected:
        print('goal rejected: the sequencer is running another job (one goal at a time)', file=sys.stderr)
        return EXIT_NO_SEQUENCER
    if run.lost:
        print('the sequencer vanished during the job: restart it and send the job again; its journal resumes '
              'the job (holes started but not confirmed are reported UNCONFIRMED, never drilled again)',
              file=sys.stderr)
        return EXIT_NO_SEQUENCER
    print_summary(run, out)
    stem = f'{run.job_id}-{time.strftime("%Y%m%dT%H%M%S")}'
    paths = write_report(report_dir, stem, run.rows(), run.events, run.trace, run.job_info())
    print('report: ' + ', '.join(str(p) for p in paths), file=out)
    if release and run.status == 'succeeded':
        _, message = client.release()
        print(f'release: {message}', file=out)
    return run.exit_code()


def print_summary(run, out):
    """Per-hole table, the result message and the measured phase breakdown."""
    rows = run.rows()
    if rows:
        print(format_hole_table(rows), file=out)
    if run.result is not None:
        print(f'\n{run.result.message}', file=out)
    breakdown = phase_breakdown(run.events)
    drilled = [r for r in rows if r.outcome is Outcome.DRILLED]
    if drilled and all(breakdown.get(p) for p in HOLE_PHASES_IN_ORDER):
        cycle, means = mean_hole_cycle_s(breakdown)
        parts = ', '.join(f'{phase.value} {seconds:.2f} s' for phase, seconds in means.items())
        print(f'cycle time {cycle:.2f} s per hole (thesis {THESIS_CYCLE_S:.0f} s): {parts}', file=out)


if __name__ == '__main__':
    sys.exit(main())
