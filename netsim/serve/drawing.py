"""The drawing of a network as SVG text for the page, cached by what it shows.

`netsim.report.draw.draw_file` writes a picture file through matplotlib; here it writes an
SVG into a private temporary folder and the text is read back. matplotlib's pyplot is not
thread-safe, so drawings are made one at a time (`_LOCK`). A drawing takes ~0.1 s, more
than the simulation of a small network, and most edits do not change it (a comment, an
analysis, a probe): it is cached under a key of everything it shows (the title, each
element's name, type, nodes and label, the nodes' domains), so only an edit that changes the
picture draws anew.
"""
from __future__ import annotations

import os
import tempfile
import threading
from collections import OrderedDict

_LOCK = threading.Lock()
_CACHE: OrderedDict = OrderedDict()
CACHE_SIZE = 64


def drawing_key(net) -> tuple:
    """Everything the drawing of `net` shows, as a hashable key."""
    from ..report.draw_labels import label_of

    els = tuple((e.name, e.etype.name, tuple(e.nodes), label_of(e), e.kind)
                for e in net.elements.values())
    return (net.title, els, tuple(sorted(net.node_domain.items())))


def svg(net, job=None) -> str:
    """The SVG text of `net`'s drawing (alone, not beside the network it is an analog of).

    Parameters
    ----------
    net : Network
    job : netsim.serve.jobs.Job, optional
        Checked before drawing (a superseded request does not draw).
    """
    key = drawing_key(net)
    with _LOCK:
        hit = _CACHE.get(key)
        if hit is not None:
            _CACHE.move_to_end(key)
            return hit
        if job is not None:
            job.check()
        from ..report.draw import draw_file

        with tempfile.TemporaryDirectory(prefix="netsim-serve-") as tmp:
            path, _ = draw_file(net, os.path.join(tmp, "network.svg"), with_source=False)
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
        i = text.find("<svg")
        text = text[i:] if i >= 0 else text     # no XML prolog or DOCTYPE: inlined in the page
        _CACHE[key] = text
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
        return text
