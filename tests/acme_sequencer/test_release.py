"""The release rule (acme_sequencer.release), without ROS."""
from acme_sequencer.release import GripReport, release_refusal


def test_the_vacuum_goes_off_only_when_no_job_runs_and_the_cobot_grips():
    assert 'is running (drilling)' in release_refusal('wing--SN-1', 'drilling', GripReport(True, 'ur'))
    assert 'no cobot_grip report from the cell' in release_refusal(None, '', None)
    refusal = release_refusal(None, '', GripReport(False, 'UR tool digital output 0'))
    assert "gripper is open (UR tool digital output 0): ACME hangs by its vacuum alone" in refusal
    assert release_refusal(None, '', GripReport(True, 'simulated cobot')) is None
