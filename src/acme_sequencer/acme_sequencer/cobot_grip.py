"""The cell's ``cobot_grip`` topic on a node (rclpy): the cell publishes it, the sequencer watches it.

Latched (transient local, reliable, depth 1): a sequencer that starts later still hears the last
word. The rule that uses it is :mod:`acme_sequencer.release`.
"""
import threading

from .release import GRIP_TOPIC, GripReport

__all__ = ['GripPublisher', 'GripWatch']


def _latched():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)


class GripWatch:
    """The latest ``cobot_grip`` report heard by ``node`` (:meth:`latest`: a GripReport or None)."""

    def __init__(self, node, callback_group=None):
        from acme_msgs.msg import CobotGrip
        self._changed = threading.Condition()
        self._report = None
        node.create_subscription(CobotGrip, GRIP_TOPIC, self._on_grip, _latched(), callback_group=callback_group)

    def _on_grip(self, msg):
        with self._changed:
            self._report = GripReport(bool(msg.closed), msg.source)
            self._changed.notify_all()

    def latest(self, wait_for_closed_s=0.0):
        """The latest report; waits up to ``wait_for_closed_s`` (wall s) for a closed one.

        A cell publishes the grip and then asks for the release: the two travel on separate DDS
        entities, so the request may be served before the report is taken (the wait covers that).
        """
        with self._changed:
            self._changed.wait_for(lambda: self._report is not None and self._report.closed, wait_for_closed_s)
            return self._report


class GripPublisher:
    """Publishes the cobot's grip for ``node``'s graph; only changes go out (the topic is latched)."""

    def __init__(self, node, source):
        from acme_msgs.msg import CobotGrip
        self._node, self._source, self._type = node, source, CobotGrip
        self._publisher = node.create_publisher(CobotGrip, GRIP_TOPIC, _latched())
        self.closed = None

    def publish(self, closed):
        if closed == self.closed:
            return
        self.closed = bool(closed)
        self._publisher.publish(self._type(closed=self.closed, source=self._source,
                                           stamp=self._node.get_clock().now().to_msg()))
