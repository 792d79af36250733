"""Composite parts (`type: part`): a part instance expanded into its inner elements.

Inner names are prefixed ``INSTANCE.``, inner nodes too, except those that a port maps to
a node of the netlist; the part's parameters are evaluated over the values the instance
gives and the part's defaults.
"""
from __future__ import annotations

import os

from ..errors import InputError
from ..read.spelling import suggest
from ..read.values import Values
from ..read.yamlpos import LMap
from .library import parts
from .probes import GROUND, canonical_node

MAX_PART_DEPTH = 16


def expand(full: str, spec: LMap, vals: Values, port_map: dict, prefix: str, depth: int,
           inner):
    """Expand a part instance: its parameters over the netlist's, its nodes prefixed, ports
    mapped. `inner(elems, vals, port_map, prefix, default_domain, base_dir, depth)` yields the
    Elements of the part's own `elements:` (the netlist reader's, so parts nest)."""
    if depth >= MAX_PART_DEPTH:
        raise InputError(f"element {full}: parts nested deeper than {MAX_PART_DEPTH}", spec.pos)
    lib = parts()
    pname = spec.get("part")
    if not isinstance(pname, str) or pname not in lib:
        raise InputError(f"element {full}: unknown part '{pname}'", spec.where("part") if "part" in spec else spec.pos,
                         suggest(pname, lib) or "parts: " + ", ".join(lib))
    part = lib[pname].spec
    ports = list(part.get("ports") or [])
    given = spec.get("ports")
    if not isinstance(given, dict):
        raise InputError(f"element {full}: 'ports' must map each port of {pname} ({', '.join(ports)})"
                         " to a node", spec.where("ports") if "ports" in spec else spec.pos)
    for k in given:
        if k not in ports:
            raise InputError(f"element {full}: part {pname} has no port '{k}'", given.where_key(k),
                             suggest(k, ports) or "ports: " + ", ".join(ports))
    missing = [p for p in ports if p not in given]
    if missing:
        raise InputError(f"element {full}: port(s) {', '.join(missing)} of {pname} not connected",
                         spec.where("ports"))
    pdefs = part.get("parameters") or {}
    for k in spec:
        if k not in ("type", "part", "ports", "domain") and k not in pdefs:
            raise InputError(f"element {full}: part {pname} has no parameter '{k}'", spec.where_key(k),
                             suggest(k, pdefs) or "parameters: " + ", ".join(pdefs))
    env: dict = {}
    pvals = Values(env, vals.warnings)
    for k, default in pdefs.items():
        if k in spec:
            env[k] = vals.quantity(spec[k], spec.where(k), f"element {full} {k}")
        elif default is None:
            raise InputError(f"element {full}: part {pname} needs parameter '{k}'", spec.pos)
        else:
            env[k] = pvals.quantity(default, pdefs.where(k), f"part {pname} parameter {k}")
    inner_map = {}
    for port, node in given.items():
        if node is None or isinstance(node, (bool, float, dict, list)):
            raise InputError(f"element {full}: port {port} is connected to {node!r}, which is not"
                             " a node name", given.where(port))
        c = canonical_node(node)
        inner_map[port] = c if c == GROUND else port_map.get(c, f"{prefix}{c}")
    blame = {k: spec.where(k) for k in pdefs if k in spec}   # values the instance gave
    try:
        yield from inner(part["elements"], Values(env, vals.warnings), inner_map, f"{full}.",
                             part.get("domain"),
                             os.path.dirname(lib[pname].file), depth + 1)
    except InputError as exc:
        # a mistake in a value the instance passed belongs at the instance, not in the part file
        culprit = _culprit(exc, part["elements"], blame, env)
        if culprit is not None:
            raise InputError(f"{exc.message} (from {pname}'s parameter '{culprit}' given here)",
                             blame[culprit], exc.hint) from None
        port = _port_culprit(exc, lib[pname].file, inner_map)
        if port is None:
            raise
        raise InputError(f"{exc.message} (from {pname}'s port '{port}' connected here)",
                         given.where(port), exc.hint) from None


def _culprit(exc, elems, blame, env):
    """The instance-given part parameter that a failing inner value used, if any."""
    from ..read.expr import ExprError, parse

    if not blame or exc.pos is None:
        return None
    for spec in elems.values():
        if not isinstance(spec, LMap):
            continue
        for key, raw in spec.items():
            if spec.where(key) != exc.pos or not isinstance(raw, str):
                continue
            try:
                names = parse(raw, env).names()
            except ExprError:
                return None
            return next((n for n in names if n in blame), None)
    return None


def _port_culprit(exc, part_file: str, inner_map: dict):
    """The port whose connection a failing inner element of the part file names, if any.

    An inner element that fails on a node the instance chose (a port joined to ground shorts
    the element behind it) is the instance's mistake, not the part's: the message quotes the
    node's netlist name, so the first port mapped to a node quoted in a message about nodes
    is the culprit."""
    pos = exc.pos
    if pos is None or not pos.file or "node" not in exc.message:
        return None
    if os.path.realpath(pos.file) != os.path.realpath(part_file):
        return None
    return next((port for port, node in inner_map.items() if f"'{node}'" in exc.message), None)
