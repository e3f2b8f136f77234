"""Hazards: stops that do not stop (issue 20). The bridge core on the serial backend and the emulated
devices on real ptys: a stop ends referencing, no motion while a stop input is active, the safe reaction
survives a board power cycle, and "Z retracted" is said only once measured."""
import threading

from acme_hw_bridge.outcomes import MoveError
from acme_hw_bridge.referencing import retract_z, run_referencing

from .conftest import D1_MAX_M, WAIT_S, LiveRequester, serial_bridge_core

STILL_M_S = 1e-3


def _servo_cycles_later(core, machine, count):
    """Wait (bounded) for ``count`` more cycles of the servo worker; the state then."""
    link = core.control.backend._servo_link
    target = link.cycles + count
    return core.wait_for(lambda s: link.cycles >= target, f'{count} servo cycles')


def test_stop_all_ends_referencing_and_the_corexy_motors_stay_where_they_braked(serial_core):
    core, machine = serial_core
    c = core.control
    box = {}
    thread = threading.Thread(target=lambda: box.setdefault('result', run_referencing(
        c, lambda: retract_z(c), lambda: c.active)), daemon=True)
    thread.start()
    core.wait_for(lambda s: max(abs(v) for v in s.joints.velocity[1:3]) > 0.005, 'homing X: the motors moving')
    with c.lock:
        c.make_safe('stop_all')
    thread.join(WAIT_S)
    assert not thread.is_alive(), 'run_referencing went on after stop_all'
    success, message = box['result']
    assert not success and 'stop_all' in message, message
    braked = core.wait_for(lambda s: max(abs(v) for v in s.joints.velocity[1:3]) < STILL_M_S, 'motors braked')
    assert not c.backend.referencing
    later = _servo_cycles_later(core, machine, 100)       # a second at the 100 Hz servo cycle
    moved = max(abs(a - b) for a, b in zip(later.joints.position[1:3], braked.joints.position[1:3]))
    assert moved < 2e-4, f'the CoreXY motors moved {moved * 1e3:.1f} mm after the stop'


def test_no_motion_at_all_while_a_stop_input_is_active_or_latched(tmp_path):
    with serial_bridge_core(tmp_path, dynamixel_homing_speed=(0.1, 1.0)) as (core, machine):
        c = core.control
        success, message = run_referencing(c, lambda: retract_z(c), lambda: c.active)
        assert success, message
        machine.io_board.press_estop(True)
        core.wait_for(lambda s: any(f.code.value == 'emergency_stop' for f in c.interlocks.active_faults),
                      'emergency stop latched')
        at_stops = core.state.joints.position      # the X-Y corner and the tilts' low stops
        # X, Y (motor A = x - y, motor B = x + y), each tilt, Z down: every one inwards, within its limits.
        moves = ((0.0, 0.01, 0.01, 0.0, 0.0), (0.0, -0.01, 0.01, 0.0, 0.0), (0.0, 0.0, 0.0, 0.05, 0.0),
                 (0.0, 0.0, 0.0, 0.0, 0.05), (-0.002, 0.0, 0.0, 0.0, 0.0))
        for move in moves:
            target = tuple(q + d for q, d in zip(at_stops, move))
            outcome = core.motion.run(target, 0.0, 0.0, LiveRequester())
            assert outcome.error is MoveError.INTERLOCK and 'emergency_stop' in outcome.message, (move, outcome)
        machine.io_board.press_estop(False)      # released, not yet cleared by home: still latched
        core.wait_for(lambda s: not s.tool.stale, 'a fresh board status')
        target = tuple(q + d for q, d in zip(at_stops, moves[0]))
        assert core.motion.run(target, 0.0, 0.0, LiveRequester()).error is MoveError.INTERLOCK
        assert max(abs(a - b) for a, b in zip(core.state.joints.position, at_stops)) < 1e-4


def test_the_safe_reaction_survives_a_board_power_cycle_mid_drill_and_says_retracted_only_when_measured(
        serial_core):
    core, machine = serial_core
    core.attach_and_press()
    thread, box = core.drill_in_thread(10.0)
    core.wait_for(lambda s: s.tool.valve_open, 'drilling')
    machine.io_board.power_cycle()        # the board restarts mid-hole: the link drops, then re-handshakes
    thread.join(WAIT_S)
    assert not box['outcome'].success
    core.wait_for(lambda s: min(machine.io_board.z_positions_m) >= D1_MAX_M - 1e-4 and not core.control.reacting,
                  'Z retracted on the board once it is back')
    assert not machine.io_board.drill_valve
    said = [line for line in core.logger.text() if 'Z retracted' in line]
    assert said and all('measured' in line for line in said), core.logger.text()
