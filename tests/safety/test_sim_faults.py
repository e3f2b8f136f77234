"""Hazards injected into the sim through its board (the firmware core): low supply air, the
emergency-stop and cobot-stop inputs, a silent HX711, a board reboot and a marginal cup. Before,
the sim had none of these: the injections did nothing and the drill ran on."""
import pytest

from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.backend import FaultCode, FaultInjection, FaultKind, JointGoal
from acme_hw_bridge.sim import SimConfig, SimMachine

from .conftest import DRILL_LIMITS, HOME, SPEEDS, sim_drilling, sim_press_and_attach, sim_run


def inject(machine, kind, target='', magnitude=0.0):
    machine.inject_fault(FaultInjection(kind, target, magnitude, machine.time_s))


def codes(state):
    return {f.code for f in state.faults}


def test_air_below_620_kpa_keeps_the_drill_closed_and_closes_an_open_one():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07))
    sim_press_and_attach(machine)
    inject(machine, FaultKind.AIR_LOW, magnitude=600e3)
    machine.set_drill(True, DRILL_LIMITS)
    state = sim_run(machine, 0.5)
    assert not state.tool.valve_open and state.tool.inhibit == fw.INHIBIT_AIR
    assert state.tool.air_pressure_pa == 600e3
    machine.inject_fault(FaultInjection(FaultKind.CLEAR))
    assert sim_run(machine, 0.5, lambda s: s.tool.valve_open)       # healthy air again: it opens
    inject(machine, FaultKind.AIR_LOW, magnitude=550e3)             # ... and the supply drops mid-hole
    state = sim_run(machine, 0.5, lambda s: not s.tool.valve_open)
    assert state and state.tool.inhibit == fw.INHIBIT_AIR and FaultCode.AIR_PRESSURE in codes(state)


@pytest.mark.parametrize('kind, code', [(FaultKind.ESTOP, FaultCode.EMERGENCY_STOP),
                                        (FaultKind.COBOT_STOP, FaultCode.COBOT_STOP)])
def test_a_stop_input_closes_the_drill_and_stops_z_where_it_is_until_released_and_cleared(kind, code):
    machine = sim_drilling()
    inject(machine, kind)
    state = sim_run(machine, 0.5, lambda s: not s.tool.valve_open)
    assert state and state.tool.inhibit == fw.INHIBIT_STOP_INPUT and code in codes(state)
    d1 = state.joints.position[0]
    machine.set_drill(False)
    machine.command_joints(JointGoal(HOME, SPEEDS))                # retract asked: Z stays stopped
    assert sim_run(machine, 1.0).joints.position[0] == pytest.approx(d1, abs=1e-4)
    machine.clear_faults()
    assert code in codes(machine.read_state())                      # still pressed: still latched
    machine.inject_fault(FaultInjection(FaultKind.CLEAR))           # released ...
    assert code in codes(sim_run(machine, 0.1))                     # ... not cleared: latched
    machine.clear_faults()
    assert code not in codes(machine.read_state())
    machine.command_joints(JointGoal(HOME, SPEEDS))
    assert sim_run(machine, 5.0, lambda s: s.joints.position[0] > 0.0759)


def test_a_silent_hx711_stops_the_press_and_the_board_faults_it():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07, load_cell_rate_hz=10.0))
    machine.command_joints(JointGoal((0.06,) + HOME[1:], SPEEDS, 1500.0, 1560.0, 2.77e6))
    assert sim_run(machine, 5.0, lambda s: s.joints.position[0] < 0.0705)
    inject(machine, FaultKind.LOAD_CELL_SILENT)
    machine.drain_force_samples()
    peak, state = 0.0, None
    for _ in range(400):
        machine.step(0.0025)
        peak = max(peak, machine.true_clamp_force_n)
    state = machine.read_state()
    assert machine.drain_force_samples() == []                      # no conversion reaches anyone
    assert FaultCode.LOAD_CELL_STALE in codes(state) and peak <= 1560.0
    assert state.joints.position[0] > 0.0705                        # the board retracts Z


def test_a_board_reboot_mid_hole_closes_the_drill_and_the_link_configures_it_again():
    machine = sim_drilling()
    d1 = machine.read_state().joints.position[0]
    inject(machine, FaultKind.BOARD_REBOOT)
    machine.step(0.0025)
    assert not machine.ground_truth().tool.drill_on                 # power-on: every output off at once
    state = sim_run(machine, 0.05, lambda s: FaultCode.COMM_LOSS in codes(s))
    assert state and 'restarted' in ' '.join(f.message for f in state.faults)
    state = sim_run(machine, 0.5, lambda s: FaultCode.COMM_LOSS not in codes(s))
    assert state and machine._link.boot_count == 2
    state = sim_run(machine, 0.5)
    assert not state.tool.valve_open and state.tool.inhibit == fw.INHIBIT_NOT_COMMANDED   # not reopened
    assert state.joints.position[0] == pytest.approx(d1, abs=2e-4)     # held where it was, not pressed on


def test_a_marginal_cup_closes_the_drill_where_the_host_still_counts_it_attached():
    machine = sim_drilling()
    inject(machine, FaultKind.VACUUM_MARGINAL, 'cup_2', 49e3)       # in the host's 48-50 kPa hysteresis band
    state = sim_run(machine, 2.0, lambda s: not s.tool.valve_open)
    assert state and state.tool.inhibit == fw.INHIBIT_VACUUM and FaultCode.VACUUM_LOST in codes(state)
    assert 45e3 < state.vacuum.vacuum_pa[1] < 50e3


def test_bad_fault_targets_are_refused():
    machine = SimMachine(SimConfig())
    with pytest.raises(ValueError, match='cup_1'):
        inject(machine, FaultKind.VACUUM_MARGINAL, 'cup_9', 49e3)
