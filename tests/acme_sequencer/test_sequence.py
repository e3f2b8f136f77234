"""The task-sequence state machine: the thesis' flow, each fault's outcome, journal records."""
import pytest

from acme_sequencer.journal import HoleJournal, Resume
from acme_sequencer.sequence import (Event, HoleResult, JobHole, Outcome, Phase, TaskSequence)

P = Phase
HOLES = [JobHole(i, f'H{i}', (0.3 + 0.025 * i, 0.25, -0.01175, 0.0, 0.0), (0.046, 0.0, 0.0, 0.0, 0.0))
         for i in range(3)]
HOLE_CYCLE = [P.POSITIONING, P.CLAMPING, P.DRILLING, P.RETRACTING]


@pytest.fixture
def journal(tmp_path):
    return HoleJournal(tmp_path, 'job')


def run(sequence, events, t0=0.0):
    """Feed events (an Event, or (Event, detail)); return the phases entered."""
    phases = []
    for step, event in enumerate(events):
        event, detail = event if isinstance(event, tuple) else (event, '')
        phases.append(sequence.handle(event, t0 + step, detail, peak_clamp_force_n=750.0, drill_time_s=5.0))
    return phases


def test_a_whole_job_follows_figure_3_11(journal):
    sequence = TaskSequence(HOLES, [2, 0, 1], journal=journal)
    assert sequence.start(0.0) is P.HOMING
    phases = run(sequence, [Event.PHASE_DONE] * 16)
    assert phases == [P.AWAITING_PLACEMENT, P.ATTACHING] + HOLE_CYCLE * 3 + [P.TERMINATING, P.DONE]
    results = sequence.ordered_results()
    assert [(r.hole_id, r.outcome) for r in results] == [('H0', Outcome.DRILLED), ('H1', Outcome.DRILLED),
                                                         ('H2', Outcome.DRILLED)]
    assert results[2].start_s < results[0].start_s  # H2 went first, as ordered
    assert results[0].peak_clamp_force_n == 750.0 and results[0].drill_time_s == 5.0
    assert all(d is Resume.SKIP_DRILLED for d, _ in
               journal.resume_decisions([(h.hole_id, h.pose_m_rad) for h in HOLES]).values())


def test_placement_confirmed_by_the_goal_skips_the_wait():
    sequence = TaskSequence(HOLES, [0], placement_confirmed=True)
    sequence.start(0.0)
    assert sequence.handle(Event.PHASE_DONE, 1.0) is P.ATTACHING


def test_attachment_retries_then_stops_without_touching_a_hole(journal):
    sequence = TaskSequence(HOLES, [0, 1, 2], journal=journal, attach_attempts=2)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE, Event.PHASE_DONE])
    assert sequence.handle(Event.ATTACH_FAILED, 3.0, 'cup_2 leaking') is P.AWAITING_PLACEMENT
    assert 'reposition ACME' in sequence.message and 'attempt 2 of 2' in sequence.message
    run(sequence, [Event.PHASE_DONE])
    assert sequence.handle(Event.ATTACH_FAILED, 5.0, 'cup_2 leaking') is P.SAFING
    assert sequence.handle(Event.PHASE_DONE, 6.0) is P.FAULTED
    assert {r.outcome for r in sequence.ordered_results()} == {Outcome.SKIPPED}
    assert 'attachment failed 2 times' in sequence.message
    assert journal.replay() == {}


def test_clamp_timeout_fails_the_hole_and_continues(journal):
    sequence = TaskSequence(HOLES, [0, 1, 2], journal=journal, placement_confirmed=True)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE, Event.PHASE_DONE, Event.PHASE_DONE])  # homed, attached, positioned
    assert sequence.handle(Event.CLAMP_TIMEOUT, 4.0, '310 N of 700 N after 5 s', peak_clamp_force_n=310.0) is P.SAFING
    assert sequence.handle(Event.PHASE_DONE, 5.0) is P.POSITIONING and sequence.current.hole_id == 'H1'
    run(sequence, [Event.PHASE_DONE] * 8, t0=6.0)
    assert sequence.phase is P.TERMINATING
    sequence.handle(Event.PHASE_DONE, 20.0)
    first = sequence.ordered_results()[0]
    assert (first.outcome, first.peak_clamp_force_n) == (Outcome.FAILED, 310.0)
    assert first.reason.startswith('clamp_timeout during clamping: 310 N of 700 N')
    assert 'drill had started' not in first.reason
    assert journal.resume_decisions([('H0', HOLES[0].pose_m_rad)])['H0'][0] is Resume.DRILL


def test_consecutive_clamp_failures_stop_the_job():
    sequence = TaskSequence(HOLES, [0, 1, 2], placement_confirmed=True, max_consecutive_failures=2)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE] * 3 + [Event.CLAMP_TIMEOUT, Event.PHASE_DONE, Event.PHASE_DONE,
                                            Event.CLAMP_TIMEOUT, Event.PHASE_DONE])
    assert sequence.phase is P.FAULTED and '2 holes failed in a row' in sequence.message
    assert [r.outcome for r in sequence.ordered_results()] == [Outcome.FAILED, Outcome.FAILED, Outcome.SKIPPED]


@pytest.mark.parametrize('event, end_phase', [(Event.VACUUM_LOST, P.FAULTED), (Event.BRIDGE_FAULT, P.FAULTED),
                                              (Event.BRIDGE_LOST, P.FAULTED), (Event.CANCEL, P.CANCELLED)])
def test_stopping_faults_while_drilling_record_a_partly_drilled_hole(journal, event, end_phase):
    sequence = TaskSequence(HOLES, [0, 1, 2], journal=journal, placement_confirmed=True)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE] * 4)  # homed, attached, positioned, clamped -> drilling
    assert sequence.phase is P.DRILLING
    assert sequence.handle(event, 9.0, 'cup_3') is P.SAFING
    assert sequence.handle(Event.PHASE_DONE, 10.0) is end_phase
    results = sequence.ordered_results()
    assert results[0].outcome is Outcome.FAILED and 'partly drilled' in results[0].reason
    assert [r.outcome for r in results[1:]] == [Outcome.SKIPPED, Outcome.SKIPPED]
    assert all(r.reason.startswith('not attempted: job stopped') for r in results[1:])
    assert 'drill off, Z retracted' in sequence.message
    decisions = journal.resume_decisions([(h.hole_id, h.pose_m_rad) for h in HOLES])
    assert [d for d, _ in decisions.values()] == [Resume.UNCONFIRMED, Resume.DRILL, Resume.DRILL]


def test_a_fault_while_making_safe_ends_the_job_and_says_safety_is_unconfirmed():
    sequence = TaskSequence(HOLES, [0], placement_confirmed=True)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE] * 3)
    sequence.handle(Event.VACUUM_LOST, 4.0, 'cup_1')
    assert sequence.handle(Event.BRIDGE_LOST, 5.0, 'no joint_states for 2 s') is P.FAULTED
    assert 'Z retraction not confirmed' in sequence.message


def test_a_fault_after_drilling_keeps_the_hole_drilled():
    sequence = TaskSequence(HOLES, [0, 1], placement_confirmed=True)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE] * 5)
    assert sequence.phase is P.RETRACTING
    run(sequence, [Event.BRIDGE_FAULT, Event.PHASE_DONE])
    assert [r.outcome for r in sequence.ordered_results()] == [Outcome.DRILLED, Outcome.SKIPPED]


def test_preset_holes_are_kept_and_not_drilled():
    preset = {1: HoleResult(1, 'H1', Outcome.UNCONFIRMED, 'started in an earlier run')}
    sequence = TaskSequence(HOLES, [0, 2], preset=preset, placement_confirmed=True)
    sequence.start(0.0)
    run(sequence, [Event.PHASE_DONE] * 11)
    assert sequence.phase is P.DONE
    assert [r.outcome for r in sequence.ordered_results()] == [Outcome.DRILLED, Outcome.UNCONFIRMED, Outcome.DRILLED]


@pytest.mark.parametrize('kwargs, match', [
    (dict(order=[0, 0]), r'order: expected each hole once'),
    (dict(order=[1], preset={1: HoleResult(1, 'H1', Outcome.SKIPPED)}), 'none that is preset'),
    (dict(order=[0], attach_attempts=0), r'expected >= 1, got 0'),
])
def test_bad_construction_is_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TaskSequence(HOLES, **kwargs)


def test_events_out_of_place_are_refused():
    sequence = TaskSequence(HOLES, [0])
    with pytest.raises(ValueError, match='expected a running sequence, got phase IDLE'):
        sequence.handle(Event.PHASE_DONE, 0.0)
    sequence.start(0.0)
    with pytest.raises(ValueError, match='expected phase CLAMPING, got HOMING'):
        sequence.handle(Event.CLAMP_TIMEOUT, 1.0)


def test_the_hole_errors_are_the_interface_constants():
    from acme_msgs.msg import HoleResult as HoleResultMsg

    from acme_sequencer.sequence import HoleError
    constants = {name: getattr(HoleResultMsg, name) for name in dir(HoleResultMsg)
                 if name.isupper() and name not in ('DRILLED', 'FAILED', 'SKIPPED', 'UNCONFIRMED', 'SLOT_TYPES')}
    assert {e.name: e.value for e in HoleError} == constants
