"""`netsim check`: validate a netlist without simulating it, and explain the network.

The netlist is loaded exactly as `netsim run` loads it (so every input error is the same
`FILE:LINE:COL: error:` line, exit 2), its frequency-domain analyses and its `analog_of`,
`map` and `scale` are validated too (as running them and `netsim compare` would), and then
the network is explained (`explain`): the states it will have (`netsim.report.check_states`)
and warnings of things that are legal but probably not meant (`netsim.report.check_notes`);
`netsim.report.check_text` writes the summary.

Finally the topology is checked as the engine checks it before assembly; a singular
network (floating nodes, across-source loops, through-source cut-sets, or equations the
exact reduction finds singular through couplers) keeps the exit status the contract gives
it (3). Only pint, numpy and networkx are imported.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import InputError, Note
from . import check_notes as notes
from .check_states import states


@dataclass
class Report:
    """What `netsim check` found out about a network."""

    net: object
    states: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    topology: object = None          # the TopologyError (SimulationError), if the network is singular


def analog_keys(net) -> list:
    """Validate `analog_of`, `map` and `scale` as `netsim compare` reads them; warn if unused."""
    import os

    doc, out = net.doc, []
    ref = doc.get("analog_of")
    if ref is not None and not isinstance(ref, str):
        raise InputError("'analog_of' must be the path of the netlist this one is the analog of",
                         doc.where("analog_of"))
    if ref is not None and not os.path.isfile(os.path.join(net.base_dir, ref)):
        out.append(Note(doc.where("analog_of"), f"analog_of: no file '{ref}' next to this netlist",
                        "netsim compare may still match it by name"))
    if ref is None:
        out += [Note(doc.where_key(k), f"'{k}' is used only with 'analog_of'") for k in ("map", "scale")
                if k in doc]
    from ..analogies.pairing import validate_analog

    validate_analog(net)                # the same checks and messages as `netsim compare`
    return out


def frequency_analyses(net):
    """Validate ac / transfer_function / modes fields without computing them (InputError):
    the same checks, and messages, as running them (`netsim.model.freq_spec.check_spec`)."""
    from ..analysis.drive import pick_source
    from ..model.freq_spec import check_spec

    for kind, an in net.analyses.items():
        if kind not in ("transient", "operating_point"):
            check_spec(net, kind, an.spec or {}, an.pos, pick_source)


def explain(net) -> Report:
    """Everything `netsim check` says about a loaded network.

    Parameters
    ----------
    net : Network

    Returns
    -------
    Report
        Its states, its warnings (`Note`s, in print order) and its `TopologyError` if the
        network is singular (kept, not raised: `netsim check` prints the rest first).

    Raises
    ------
    InputError
        A frequency analysis, `analog_of`, `map` or `scale` that running would refuse.
    """
    from ..engine.topology import TopologyError, check

    frequency_analyses(net)
    rep = Report(net, states(net))
    rep.warnings += list(getattr(net, "warnings", ()))   # found while reading values
    for fn in (notes.unused_parameters, notes.node_warnings, notes.suspicious_values,
               notes.stiffness, notes.source_at_start, notes.impulses, notes.run_size,
               analog_keys, notes.segments):
        rep.warnings += fn(net)
    try:
        check(net)
    except TopologyError as exc:
        rep.topology = exc
    if rep.topology is None and rep.states.get("error") is not None:
        rep.topology = rep.states["error"]   # singular through couplers: the reduction saw it
    return rep
