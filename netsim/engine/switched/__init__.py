"""Switched elements (extension B2): stops, friction, ideal diodes and time switches.

Each is linear in each of its modes, so a network with switched elements is a sequence of
linear networks. `stamp` writes each kind's row per mode (called by `engine.assemble`),
`guards` the linear forms of the state whose sign changes are the events, `modes` one
mode configuration's reduced system (built once per configuration), `locate` finds the
first event of a stretch on the exact solution, and `run` is the transient: integrate each
configuration exactly, land on each event, switch, restart consistently.
"""
from __future__ import annotations

from ...model.kinds import KINDS


def has_switched(net) -> bool:
    """Whether the network has a switched element (a kind with modes)."""
    return any(KINDS[el.etype.kind].modes for el in net.elements.values())
