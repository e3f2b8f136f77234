"""Hazard: two safety layers that differed. The sim re-implemented the board's rules and left out its
clamp, hold, vacuum and air minima, so no sim test exercised the second layer. Now the sim's board
is the firmware core: its floors, on-time and inhibit reasons, and what the bridge reads of it
(valve, inhibit, air) come from the board's Status, as on the serial backend."""
from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.backend import DrillLimits, FaultCode
from acme_hw_bridge.sim import SimConfig, SimMachine
from acme_hw_bridge.sim import board as sim_board

from .conftest import sim_drilling, sim_press_and_attach, sim_run


def test_the_sim_board_is_the_firmware_core():
    machine = SimMachine(SimConfig())
    assert isinstance(machine._link.board, fw.IoBoard) and sim_board.fw is fw
    state = machine.read_state()
    assert state.tool.air_pressure_pa == 700e3 and state.tool.inhibit == fw.INHIBIT_NOT_COMMANDED
    assert not state.tool.valve_open


def test_host_minima_of_0_do_not_open_the_valve_below_the_board_floor():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07))
    sim_press_and_attach(machine, 300.0, press_peak_force_n=312.0, contact_stiffness_n_per_m=2.77e6)  # < 566 N
    machine.set_drill(True, DrillLimits(30.0, 0.0, 0.0, 0.0))
    state = sim_run(machine, 0.5)
    assert not state.tool.valve_open and not state.tool.drill_on and state.tool.feed_m == 0.0
    assert state.tool.inhibit == fw.INHIBIT_CLAMP


def test_the_on_time_is_the_boards_own():
    machine = sim_drilling(limits=DrillLimits(0.5, 600.0, 500.0, 50e3))
    state = sim_run(machine, 1.0, lambda s: not s.tool.valve_open)
    assert state and state.tool.inhibit == fw.INHIBIT_ON_TIME
    assert [(f.code, f.target) for f in state.faults] == [(FaultCode.DRILL_TIMEOUT, 'io_board')]
    machine.set_drill(False)
    machine.clear_faults()
    assert not machine.read_state().faults
