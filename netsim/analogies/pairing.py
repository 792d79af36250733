"""How the probes of two netlists pair, as `netsim compare` pairs them (the contract's rules).

A netlist that says `analog_of:` the other pairs its probes through `map:` (probe: probe,
node: node or element: element) and converts its values into the other's units with
`scale: {across: S1, through: S2}` (or one such mapping per domain, keyed by the domain of
the other's probe); otherwise probes pair by name. `plan` makes the pairs
without simulating; `validate_analog` checks an analog's own `map` and `scale` (what
`netsim check` says of them).
"""
from __future__ import annotations

import os

from ..errors import InputError
from ..model.probes import GROUND, is_ground, parse_probe


def is_analog_of(analog, other) -> bool:
    """Does `analog` say `analog_of:` the other netlist (by path, file name or name)?"""
    ref = analog.doc.get("analog_of")
    if not isinstance(ref, str):
        return False
    path = os.path.normpath(os.path.join(analog.base_dir, ref))
    if not other.file.startswith("<") and os.path.realpath(path) == os.path.realpath(other.file):
        return True
    stem = os.path.splitext(os.path.basename(ref))[0]
    return stem == other.name or os.path.basename(ref) == os.path.basename(other.file)


class Mapping:
    """The `map:` of an analog netlist, read both ways."""

    def __init__(self, analog, source):
        raw = analog.doc.get("map") or {}
        if not isinstance(raw, dict):
            raise InputError("'map' must be a mapping of this netlist's names to the other's",
                             analog.doc.where("map"))
        self.probe, self.node, self.elem = {}, {}, {}      # analog -> source
        for k, v in raw.items():
            pos = raw.where_key(k)
            k, v = str(k), str(v)
            if "(" in k:
                try:
                    self.probe[parse_probe(k).text.replace(" ", "")] = parse_probe(v).text.replace(" ", "")
                except ValueError as exc:
                    raise InputError(f"map: {exc}", pos) from None
            elif k in analog.node_domain or is_ground(str(k).strip()):
                self.node[_node(k)] = _node(v)
            elif k in analog.elements:
                self.elem[k] = v
            else:
                raise InputError(f"map: '{k}' is no node, element or probe of {analog.name}", pos)
        self.probe_inv = {v: k for k, v in self.probe.items()}
        self.node_inv = {v: k for k, v in self.node.items()}
        self.elem_inv = {v: k for k, v in self.elem.items()}

    def to_analog(self, text: str) -> str | None:
        """The analog's probe paired with a source probe, or None."""
        key = text.replace(" ", "")
        if key in self.probe_inv:
            return self.probe_inv[key]
        return _translate(text, self.node_inv, self.elem_inv)

    def to_source(self, text: str) -> str | None:
        key = text.replace(" ", "")
        if key in self.probe:
            return self.probe[key]
        return _translate(text, self.node, self.elem)


def _key(text: str) -> tuple:
    """A probe's identity: i(E) and f(E) are one probe, spaces do not matter."""
    ref = parse_probe(text)
    return ref.letter, ref.targets


def _node(name: str) -> str:
    return GROUND if is_ground(str(name).strip()) else name


def _translate(text, nodes: dict, elems: dict):
    ref = parse_probe(text)
    if ref.letter == "f":
        target = elems.get(ref.targets[0])
        return None if target is None else f"{text.strip()[0]}({target})"
    mapped = [GROUND if n == GROUND else nodes.get(n) for n in ref.targets]
    if any(m is None for m in mapped):
        return None
    return f"{ref.letter}({','.join(mapped)})"


def validate_analog(analog) -> None:
    """The checks `compare` makes of an analog netlist's own `scale` and `map` (InputError at
    the key that is wrong), without the other netlist: what `netsim check` says of them."""
    scale_table(analog)
    Mapping(analog, None)


def _scale_entries(analog) -> dict:
    """The `scale:` mapping as {domain: its {across, through} mapping}: the flat form under
    the key None (it applies to every probe), the per-domain form under each domain."""
    from ..model.library import domains

    raw = analog.doc.get("scale") or {}
    if not isinstance(raw, dict):
        raise InputError("'scale' must be {across: S1, through: S2}, or one such mapping per"
                         " domain", analog.doc.where("scale"))
    if not raw or any(k in ("across", "through") for k in raw):
        for k in raw:
            if k not in ("across", "through"):
                raise InputError(f"scale: unknown key '{k}'", raw.where_key(k), "keys: across, through")
        return {None: raw}
    out = {}
    for k, v in raw.items():
        if k not in domains():
            raise InputError(f"scale: '{k}' is no domain", raw.where_key(k),
                             "keys: across, through; or a domain's name with {across, through}")
        if not isinstance(v, dict):
            raise InputError(f"scale {k}: must be {{across: S1, through: S2}}", raw.where(k))
        for key in v:
            if key not in ("across", "through"):
                raise InputError(f"scale {k}: unknown key '{key}'", v.where_key(key),
                                 "keys: across, through")
        out[str(k)] = v
    return out


def scale_table(analog) -> dict:
    """{domain: (across factor, through factor)} in SI of the analog's `scale:`; the flat
    form's factors under the key None. A domain it does not name has factors (1, 1)."""
    from ..read.values import Values

    vals = Values(analog.parameters)
    out = {}
    for dom, raw in _scale_entries(analog).items():
        pair = []
        for k in ("across", "through"):
            if k in raw:
                q = vals.quantity(raw[k], raw.where(k), f"scale {k}")
                pair.append(float(q.to_base_units().magnitude))
            else:
                pair.append(1.0)
        out[dom] = tuple(pair)
    return out


def scale_factors(analog, domain: str | None = None) -> tuple:
    """(across, through) factors of the analog's `scale:` for a probe of `domain` (the flat
    form's for every domain)."""
    table = scale_table(analog)
    return table.get(None) or table.get(domain) or (1.0, 1.0)


def scale_units(analog, domain: str | None = None, flat_for=None) -> dict:
    """The unit each `scale` entry for `domain` was written with, or None for a bare number
    or no entry (the flat form's for every domain, or for those in `flat_for` when given)."""
    from ..read.values import Values

    entries = _scale_entries(analog)
    if None in entries:
        raw = entries[None] if flat_for is None or domain in flat_for else {}
    else:
        raw = entries.get(domain) or {}
    vals = Values(analog.parameters)
    out = {}
    for k in ("across", "through"):
        out[k] = None
        if k in raw:
            q = vals.quantity(raw[k], raw.where(k), f"scale {k}")
            if not q.dimensionless:
                out[k] = q.units
    return out


def flat_domains(source, analog):
    """The source domains the flat `scale: {across, through}` applies to: every one for a
    one-domain source (the base contract), else those the analog has no node of (the one
    converted domain: a loudspeaker's translational part, not its electrical part)."""
    doms = set(source.node_domain.values())
    return None if len(doms) <= 1 else doms - set(analog.node_domain.values())


def _factors(table, domain, flat_for) -> tuple:
    """(across, through) factors for a source probe of `domain`."""
    if None in table:
        return table[None] if flat_for is None or domain in flat_for else (1.0, 1.0)
    return table.get(domain) or (1.0, 1.0)


def plan(net_a, net_b) -> tuple:
    """Pair the probes of two netlists, without simulating.

    Parameters
    ----------
    net_a, net_b : Network

    Returns
    -------
    tuple
        (pairs, unpaired): pairs are (A's probe, B's probe, factor) with B × factor in A's
        units; unpaired are A's (or the source's) probe texts with no partner.
    """
    from ..model.analyses import resolve_probe

    b_is_analog = is_analog_of(net_b, net_a)
    a_is_analog = not b_is_analog and is_analog_of(net_a, net_b)
    pairs, unpaired = [], []
    if b_is_analog or a_is_analog:
        analog, source = (net_b, net_a) if b_is_analog else (net_a, net_b)
        mp = Mapping(analog, source)
        table = scale_table(analog)
        flat_for = flat_domains(source, analog)
        cands = [(p.text, mp.to_analog(p.text)) for p in source.probes]
        seen = {_key(c[0]) for c in cands}
        for p in analog.probes:  # the analog's own probes that pair with the source too
            s = mp.to_source(p.text)
            if s is not None and _key(s) not in seen:
                cands.append((s, p.text))
                seen.add(_key(s))
        for s_text, an_text in cands:
            if an_text is None:
                unpaired.append(s_text)
                continue
            try:
                sp = resolve_probe(source, s_text, source.doc.pos)
                ap = resolve_probe(analog, an_text, analog.doc.where("map"))
            except InputError:
                unpaired.append(s_text)
                continue
            through = sp.ref.letter == "f" or sp.ref.element       # x(E), a(E) are through-like
            s_across, s_through = _factors(table, sp.domain, flat_for)
            f = s_through if through else s_across                 # analog × f = source
            if b_is_analog:
                pairs.append((sp, ap, f))
            else:
                pairs.append((ap, sp, 1.0 / f))
    else:
        for p in net_a.probes:
            try:
                pairs.append((p, resolve_probe(net_b, p.text, net_b.doc.pos), 1.0))
            except InputError:
                unpaired.append(p.text)
    if not pairs:
        raise InputError(f"no probe of {net_a.name} pairs with one of {net_b.name}", net_b.where(),
                         "give B 'analog_of:' and 'map:', or use the same node and element names")
    return pairs, unpaired
