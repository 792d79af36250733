"""Planar duality for the impedance analogy: meshes of the network become nodes.

Each element is an edge; subdividing every edge with a midpoint makes the graph simple
(parallel springs and dampers are common), networkx finds a planar embedding, and the
faces of that embedding are the meshes. Each element then joins the face on one side to
the face on the other, the same side for every element, so KCL of the dual at a face is
KVL of the original around it and KVL of the dual around a node is KCL of the original.
"""
from __future__ import annotations

from ..errors import InputError
from ..model.probes import GROUND


def _embedding(net):
    """A planar embedding of the network with every element's edge subdivided by a midpoint
    (so parallel elements make a simple graph); an InputError if it is not planar."""
    import networkx as nx

    g = nx.Graph()
    for name, el in net.elements.items():
        mid = ("edge", name)
        g.add_edge(el.nodes[0], mid)
        g.add_edge(mid, el.nodes[1])
    planar, emb = nx.check_planarity(g)
    if not planar:
        raise InputError(
            f"{net.name} is not planar, so it has no planar dual and no impedance analog",
            net.where(), "use --analogy mobility, which keeps the topology")
    return emb


def _faces(net, emb):
    """Face id of each half-edge (u, mid) and the elements around each face."""
    side, faces = {}, []
    for name, el in net.elements.items():
        mid = ("edge", name)
        for start in (el.nodes[0], el.nodes[1]):
            if (start, mid) in side:
                continue
            walk = emb.traverse_face(start, mid)
            fid = len(faces)
            elems = []
            for u, v in zip(walk, walk[1:] + walk[:1]):
                if isinstance(v, tuple) and v[0] == "edge":
                    side[(u, v)] = fid
                    if v[1] not in elems:
                        elems.append(v[1])
            faces.append(elems)
    return side, faces


def face_nodes(net, table, grounded=None, prefix: str = "m") -> tuple:
    """Ends of each dual element (face on one side, face on the other) and the named faces.

    The face that becomes ground is the one that meets the most elements whose dual must
    be grounded (masses), else the largest face touching ground: the outer mesh. `net` may
    be a view of one domain's sub-network (`elements`, `name`, `where`); `grounded` then
    names its branches whose dual must be grounded (default: from `table`), and the other
    faces are named `prefix` + 1, 2, ...
    """
    from ..model.library import element_types

    emb = _embedding(net)
    side, faces = _faces(net, emb)
    ends = {}
    for name, el in net.elements.items():
        mid = ("edge", name)
        ends[name] = (side[(el.nodes[0], mid)], side[(el.nodes[1], mid)])
        if ends[name][0] == ends[name][1]:
            raise InputError(
                f"element {name} is a bridge (it alone joins two parts of {net.name}), so its"
                " impedance dual would be shorted", el.pos, "use --analogy mobility")
    if grounded is None:
        grounded = [n for n, el in net.elements.items()
                    if element_types()[table[el.etype.name][0]].grounded]
    grounded = list(grounded)
    touching = [i for i, f in enumerate(faces)
                if any(GROUND in net.elements[e].nodes for e in f)] or list(range(len(faces)))
    if grounded:
        score = [(sum(1 for n in grounded if i in ends[n]), len(faces[i]), -i) for i in range(len(faces))]
    else:
        score = [(int(i in touching), len(faces[i]), -i) for i in range(len(faces))]
    ground = max(range(len(faces)), key=lambda i: score[i])
    missing = [n for n in grounded if ground not in ends[n]]
    if missing:
        raise InputError(
            f"under the impedance analogy {', '.join(missing)} would become masses between two"
            " moving nodes; no mesh of the circuit touches all of them", net.elements[missing[0]].pos,
            "use --analogy mobility")
    if grounded:  # orient so that grounded duals run node -> ground for every element at once
        flip = sum(1 for n in grounded if ends[n][0] == ground) > len(grounded) / 2
    else:
        flip = False
    names, k = {}, 1
    for i in range(len(faces)):
        if i == ground:
            names[i] = GROUND
        else:
            names[i] = f"{prefix}{k}"
            k += 1
    out = {n: (names[b], names[a]) if flip else (names[a], names[b]) for n, (a, b) in ends.items()}
    labelled = {names[i]: f for i, f in enumerate(faces)}
    return out, labelled
