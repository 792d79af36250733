"""Reference copy (netsim/topology.py before union-find and scipy), for differential tests.

Topology checks on the network graph (networkx), before any matrix is built.

A network has no unique solution when a group of nodes has no path to ground (its across
variables float), when across sources form a loop (they fight), or when through sources
alone connect a group of nodes to the rest (a cut-set of through sources: the through
variable has nowhere to go). Each is reported in the user's terms, naming nodes and elements.
"""
from __future__ import annotations

from netsim.errors import SimulationError
from netsim.model.probes import GROUND


class TopologyError(SimulationError):
    """A singular network explained by its topology (exit 3, as the contract lists it)."""


def graph(net, skip_kinds=()):
    """The network as a networkx MultiGraph: nodes, and one edge per element (key = its name)."""
    import networkx as nx

    g = nx.MultiGraph()
    g.add_node(GROUND)
    g.add_nodes_from(net.nodes)
    for el in net.elements.values():
        if el.kind not in skip_kinds:
            g.add_edge(el.nodes[0], el.nodes[1], key=el.name, kind=el.kind)
    return g


def check(net):
    """Raise TopologyError if the network is singular by its structure."""
    import networkx as nx

    _across_loops(net)
    g = graph(net, skip_kinds=("through_source",))
    for comp in nx.connected_components(g):
        if GROUND in comp:
            continue
        nodes = [n for n in net.nodes if n in comp]
        sources = [e.name for e in net.elements.values()
                   if e.kind == "through_source" and (set(e.nodes) & comp)]
        first = net.elements[next(e for e in net.elements if set(net.elements[e].nodes) & comp)]
        shown = ", ".join(f"'{n}'" for n in nodes)
        if sources:
            msg = (f"node(s) {shown} connect to the rest of the network only through the source(s) "
                   f"{', '.join(sources)}: a cut-set of through sources, whose through variable"
                   " has nowhere to go")
        else:
            msg = f"node(s) {shown} have no path to ground, so their across variable floats"
        hint = _hint(net, nodes)
        raise TopologyError(msg, first.pos, hint)


def _hint(net, nodes):
    doms = {net.node_domain[n] for n in nodes}
    if doms == {"translational"}:
        return "add a mass on one of them, or a spring or damper to ground"
    if doms == {"electrical"}:
        return "add a resistor to ground (a large one will do)"
    return "connect them to ground with a passive element"


def _across_loops(net):
    """Across sources in a loop (or in parallel) over-determine the across variables."""
    import networkx as nx

    forest = nx.Graph()
    for el in net.elements.values():
        if el.kind != "across_source":
            continue
        a, b = el.nodes
        if forest.has_node(a) and forest.has_node(b) and nx.has_path(forest, a, b):
            path = nx.shortest_path(forest, a, b)
            names = [forest.edges[u, v]["name"] for u, v in zip(path, path[1:])] + [el.name]
            raise TopologyError(
                f"the across sources {', '.join(names)} form a loop: they fix the same across"
                " difference twice", el.pos,
                "remove one of them, or put a passive element in series")
        forest.add_edge(a, b, name=el.name)
