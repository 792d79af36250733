"""One simulation of a study: a network's own transient analysis, on the engine's own function.

The studies sit below the public API (`netsim.simulate` is the README's, for scripts), so they
call `netsim.engine.transient.simulate_transient` themselves; this is what `netsim.simulate`
does with no analysis given, the same error included when there is no transient.
"""
from __future__ import annotations

from ..errors import InputError


def simulate(net, probes=None, progress=None):
    """The netlist's `transient` analysis of `net`; a `TransientResult`.

    Parameters
    ----------
    net : Network
        A loaded network (netsim.model.netlist.load / loads).
    probes : list of str, optional
        Probe texts to record instead of the netlist's.
    progress : callable, optional
        Called now and then with the simulated time reached (s).
    """
    from ..engine.transient import simulate_transient
    from ..model.analyses import resolve_probe

    tr = net.analyses.get("transient")
    if tr is None:
        raise InputError("the netlist has no transient analysis", net.where(),
                         "add analyses: {transient: {stop: 1 s, step: 1 ms}}")
    prs = None if probes is None else [resolve_probe(net, p, net.where()) for p in probes]
    return simulate_transient(net, tr, prs, progress)
