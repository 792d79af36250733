"""The networkx form of the index-1 test, formerly the engine's: the reference that
`netsim.engine.topology.index_one` (union-find, no graph library) is tested against."""
import networkx as nx

from netsim.model.probes import GROUND


def index_one(net) -> bool:
    """True when the network has no loop of across sources and A-kind elements and no
    cut-set of through sources and T-kind elements: then E·ẋ + G·x = B·u is index 1."""
    loops = nx.MultiGraph()
    loops.add_node(GROUND)
    for el in net.elements.values():
        if el.kind == "A":
            loops.add_edge(*el.nodes)
    for el in net.elements.values():
        if el.kind == "across_source":
            a, b = el.nodes
            if loops.has_node(a) and loops.has_node(b) and nx.has_path(loops, a, b):
                return False
            loops.add_edge(a, b)
    merged = nx.Graph()
    merged.add_nodes_from(net.nodes + [GROUND])
    for el in net.elements.values():
        if el.kind in ("A", "D", "across_source"):
            merged.add_edge(*el.nodes)
    comp = {}
    for i, c in enumerate(nx.connected_components(merged)):
        for nd in c:
            comp[nd] = i
    return not any(comp[el.nodes[0]] != comp[el.nodes[1]]
                   for el in net.elements.values() if el.kind in ("T", "through_source"))
