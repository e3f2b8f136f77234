"""Test-wide set-up: every pytest run talks DDS in a ROS domain of its own, on this host only.

Set ROS_DOMAIN_ID yourself to override. Processes started by tests inherit the domain.
"""
import ast
import functools
import sys
import threading

from acme_common.domain import isolate_ros_domain

isolate_ros_domain()


def _serialise_ast_parse():
    """One ``ast.parse`` at a time, on CPython before 3.11.8.

    There, two threads parsing at once can fail with "SystemError: AST constructor recursion depth
    mismatch" (cpython gh-106905, fixed by PR 113035). pytest parses test sources to report a failure
    while an rclpy spin thread formats its own traceback (3.11's traceback parses for its ^^^ marks),
    and the SystemError ends the whole session as an INTERNALERROR. Re-entrant: a garbage-collection
    callback may parse inside a parse on the same thread.
    """
    lock = threading.RLock()
    parse = ast.parse

    @functools.wraps(parse)
    def serialised(*args, **kwargs):
        with lock:
            return parse(*args, **kwargs)
    ast.parse = serialised


if (3, 11) <= sys.version_info[:3] < (3, 11, 8):
    _serialise_ast_parse()
