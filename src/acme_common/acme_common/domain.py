"""Give a process (a test run, a benchmark) a ROS domain of its own on this host.

The domain is held by an exclusive lock on a file in the temp directory for as long as the
process lives, so parallel runs never hear each other's nodes, and discovery stays on localhost.
"""
import fcntl
import os
import tempfile

__all__ = ['isolate_ros_domain']

_DOMAIN_IDS = range(1, 102)  # Fast DDS maps 0..232 to ports on Linux; stay well inside.
_held_locks = []


def isolate_ros_domain():
    """Set ROS_DOMAIN_ID (unless already set) to a domain no other process of this host holds.

    Also restricts discovery to localhost. Returns the domain id in use.
    """
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if 'ROS_DOMAIN_ID' in os.environ:
        return int(os.environ['ROS_DOMAIN_ID'])
    for domain_id in _DOMAIN_IDS:
        lock_file = open(os.path.join(tempfile.gettempdir(), f'acme-ros-domain-{domain_id}.lock'), 'w')
        try:
            fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock_file.close()
            continue
        _held_locks.append(lock_file)
        os.environ['ROS_DOMAIN_ID'] = str(domain_id)
        return domain_id
    raise RuntimeError(f'every ROS domain in {_DOMAIN_IDS} is held by another process of this host')
