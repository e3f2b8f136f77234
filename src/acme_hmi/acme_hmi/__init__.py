"""Operator panel of ACME: an offline web application served by a client node of the graph (see README.md)."""

__version__ = "0.1.0"
