"""ACME's mechanism as its servos feel it: the CoreXY carriage between its end stops, the tilts at theirs.

The servos of `DynamixelBusEmulator` move freely; with this stage attached, a carriage or tilt
driven past an end stop stays there, the servos pushing against it stall (velocity 0, the current
at the servo's Goal Current): what the homing procedure's hard-stop detection needs to find.
Positions are physical (the frame the `SerialConfig` joint mapping holds in while the servos keep
their turn count), so a servo that lost its turn count still meets the stop where it really is.
"""
__all__ = ['AcmeStage']


class AcmeStage:
    """End stops of the carriage (X, Y, m) and of the two tilts (rad), over the servos of `joints`.

    Parameters
    ----------
    joints : sequence of 4 ServoJoint
        Corexy A, corexy B, tilt B, tilt A (``SerialConfig.servo_joints()``).
    x_range_m, y_range_m : (float, float)
        Carriage travel between its end stops, m.
    tilt_range_rad : (float, float)
        Tilt travel between its hard stops, rad.
    """

    def __init__(self, joints, x_range_m, y_range_m, tilt_range_rad):
        self.joints = tuple(joints)
        self.x_range_m, self.y_range_m, self.tilt_range_rad = x_range_m, y_range_m, tilt_range_rad

    def constrain(self, servos):
        """Push every servo back inside the stops it crossed (emulator lock held)."""
        joint_a, joint_b, *tilts = self.joints
        a, b = servos[joint_a.servo_id], servos[joint_b.servo_id]
        la, lb = joint_a.to_joint(a.position_rad), joint_b.to_joint(b.position_rad)
        x, y = (la + lb) / 2.0, (lb - la) / 2.0
        stopped_x, stopped_y = _clamp(x, self.x_range_m), _clamp(y, self.y_range_m)
        blocked = (stopped_x, stopped_y) != (x, y)
        if blocked:
            a.position_rad = joint_a.to_shaft(stopped_x - stopped_y)
            b.position_rad = joint_b.to_shaft(stopped_x + stopped_y)
            a.velocity_rad_s = b.velocity_rad_s = 0.0
        a.blocked = b.blocked = blocked
        for joint in tilts:
            servo = servos[joint.servo_id]
            angle = joint.to_joint(servo.position_rad)
            stopped = _clamp(angle, self.tilt_range_rad)
            servo.blocked = stopped != angle
            if servo.blocked:
                servo.position_rad, servo.velocity_rad_s = joint.to_shaft(stopped), 0.0


def _clamp(value, bounds):
    return min(max(value, bounds[0]), bounds[1])
