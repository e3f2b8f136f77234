"""ACME's frame names, as its URDF names them, and the prefix every node puts before them.

Every ``header.frame_id`` a node publishes is a link of the URDF (``acme-description``), prefixed
with ``frame_prefix`` (``config/description.yaml``, its ``/**`` section: every node given the file
reads it), so that two ACMEs share one TF tree and a recording's frames all resolve on /tf.
"""
from rcl_interfaces.msg import ParameterDescriptor

__all__ = ['MOUNT_FRAME', 'BASE_FRAME', 'TCP_FRAME', 'FRAME_PREFIX_PARAMETER', 'frame_prefix']

#: The frame bolted to the cobot's flange (tool0).
MOUNT_FRAME = 'acme_mount'
#: ACME's base {0}: tcp_pose is given in it.
BASE_FRAME = 'acme_base'
#: The nose point (the tool centre point): the clamp force acts and the AVC's accelerometer measures there.
TCP_FRAME = 'acme_tcp'
FRAME_PREFIX_PARAMETER = 'frame_prefix'


def frame_prefix(node):
    """The node's ``frame_prefix`` parameter (declared read-only on first use, default '')."""
    if not node.has_parameter(FRAME_PREFIX_PARAMETER):
        node.declare_parameter(FRAME_PREFIX_PARAMETER, '', ParameterDescriptor(
            description='prepended to every frame id this node publishes (e.g. acme2_ for a second ACME in '
                        'one TF tree); the URDF and /tf use the same', read_only=True))
    return str(node.get_parameter(FRAME_PREFIX_PARAMETER).value)
