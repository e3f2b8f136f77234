"""Names of the statuses ACME's nodes publish on ``/diagnostics`` (one topic for the whole ROS domain).

A name carries the node's namespace, ``<ns>/<node>: <item>`` (``/acme/bridge: servos``), so two ACMEs
in one cell keep rows of their own in an aggregator or a monitor; diagnostic_aggregator's analyzers
(``config/diagnostics_analyzers.yaml``) group them by that prefix.
"""

__all__ = ['status_name']


def status_name(namespace, node, item):
    """``<namespace>/<node>: <item>``; the root namespace gives ``/<node>: <item>``."""
    return f'{namespace.rstrip("/")}/{node}: {item}'
