"""The recorder's graph tests reuse the sequencer tests' graph (sim bridge process + in-process nodes)."""
from tests.acme_sequencer.conftest import Client, Graph, client, graph, ros, sim_speed  # noqa: F401
