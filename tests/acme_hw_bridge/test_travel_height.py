"""The bridge refuses X-Y travel below the retract height a job chose (MoveTo.min_travel_z)."""
import pytest

from acme_hw_bridge.interlocks import CommandRefusedError
from acme_hw_bridge.motion import check_travel_height, move_phases

PANEL = (0.030, 0.10, 0.20, 0.0, 0.0)   # pressed on the panel


def test_travel_below_the_chosen_height_is_refused():
    sideways = (0.031, 0.12, 0.20, 0.0, 0.0)   # only 1 mm up while moving 20 mm
    with pytest.raises(CommandRefusedError, match=r"X-Y travel at d1 31\.00 mm is below the job's retract height "
                                                  r"55\.00 mm"):
        check_travel_height(PANEL, sideways, 0.055, 2e-4)


def test_travel_at_or_above_the_height_and_pure_z_moves_pass():
    up_and_over = (0.055, 0.12, 0.20, 0.0, 0.0)
    check_travel_height(PANEL, up_and_over, 0.055, 2e-4)
    assert move_phases(PANEL, up_and_over)[0][0] == 0.055          # Z first, then the travel at that height
    check_travel_height(PANEL, (0.027, 0.10, 0.20, 0.0, 0.0), 0.055, 2e-4)   # the press: Z only
    check_travel_height(PANEL, (0.031, 0.12, 0.20, 0.0, 0.0), 0.0, 2e-4)     # no height asked for
