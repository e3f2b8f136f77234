"""The bridge's typed outcome codes are the interface's constants, value for value."""
import pytest
from acme_msgs.action import Drill, MoveTo

from acme_hw_bridge.outcomes import DrillError, MoveError


@pytest.mark.parametrize('codes, result', [(MoveError, MoveTo.Result), (DrillError, Drill.Result)])
def test_codes_equal_the_interface_constants(codes, result):
    constants = {name: getattr(result, name) for name in dir(result)
                 if name.isupper() and isinstance(getattr(result, name), int)}
    assert {code.name: int(code) for code in codes} == constants
