"""`netsim compare`: two netlists simulated on one time grid, their probes paired and checked.

Pairing follows the contract: a netlist that says `analog_of:` the other pairs its probes
through `map:` (probe: probe, node: node or element: element) and converts its values
into the other's units with `scale: {across: S1, through: S2}`; otherwise probes pair by
name. Each pair reports both RMS values, the largest difference and that difference
relative to A's RMS.
"""
from __future__ import annotations

import glob
import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..model.kinds import KINDS, A
from ..model.probes import GROUND, is_ground, parse_probe
from ..tables import table_text


def resolve_name(name: str, root: str = ".") -> str:
    """A netlist's path, or its name, looked for in netlists/ as the contract says
    (`netlists/NAME.yaml`, else the single `netlists/*_NAME.yaml`), and when netlists/ has
    no answer, the same in the current folder (`./NAME.yaml`, else the single
    `./*_NAME.yaml`), so names work inside netlists/ too. Several matches in a folder are
    an input error listing them; netlists/ answering first keeps the contract's results
    in the project's root whatever lies beside it (the tutorial's `rail_elec.yaml`)."""
    if os.path.isfile(name):
        return name
    folders = [os.path.normpath(os.path.join(root, "netlists")), os.path.normpath(root)]
    seen = set()
    for folder in folders:
        if os.path.realpath(folder) in seen:     # root/netlists may be root itself
            continue
        seen.add(os.path.realpath(folder))
        direct = os.path.normpath(os.path.join(folder, f"{name}.yaml"))
        if os.path.isfile(direct):
            return direct
        found = sorted(os.path.normpath(p) for p in glob.glob(os.path.join(folder, f"*_{glob.escape(name)}.yaml"))
                       if os.path.isfile(p))
        if len(found) == 1:
            return found[0]
        if found:
            raise InputError(f"'{name}' matches several netlists: {', '.join(found)}", None,
                             "give the file's path")
    tried = [os.path.join(f, pat) if f != "." else "./" + pat
             for f in folders for pat in (f"{name}.yaml", f"*_{name}.yaml")]
    raise InputError(f"no netlist '{name}': not a file, nor {', '.join(tried[:-1])} or {tried[-1]}")


@dataclass
class Pair:
    """One probe of A paired with one of B; `factor` converts B's values into A's units."""

    a: str
    b: str
    factor: float = 1.0
    rms_a: float = 0.0
    rms_b: float = 0.0
    max_abs_diff: float = 0.0
    rel_diff: float = 0.0
    ok: bool = True

    def as_dict(self) -> dict:
        return {"a": self.a, "b": self.b, "rms_a": self.rms_a, "rms_b": self.rms_b,
                "max_abs_diff": self.max_abs_diff, "rel_diff": self.rel_diff, "ok": self.ok}


@dataclass
class Comparison:
    """The result of comparing two netlists."""

    a_name: str
    b_name: str
    t: np.ndarray
    pairs: list
    a_values: np.ndarray          # one row per pair, A's units
    b_values: np.ndarray          # one row per pair, B scaled into A's units
    units: list
    unpaired: list = field(default_factory=list)
    tol: float = 1e-6
    unit_warnings: list = field(default_factory=list)   # pairs whose units do not correspond

    @property
    def ok(self) -> bool:
        return all(p.ok for p in self.pairs)

    def as_dict(self) -> dict:
        return {"pairs": [p.as_dict() for p in self.pairs], "ok": self.ok}

    def table(self) -> str:
        rows = [("pair", "RMS A", "RMS B scaled", "max |A-B|", "rel diff", "ok")]
        for p in self.pairs:
            rows.append((f"{p.a} <-> {p.b}", f"{p.rms_a:.6g}", f"{p.rms_b:.6g}",
                         f"{p.max_abs_diff:.3g}", f"{p.rel_diff:.3g}", "ok" if p.ok else "NO"))
        return table_text(rows)


def _is_analog_of(analog, other) -> bool:
    """Does `analog` say `analog_of:` the other netlist (by path, file name or name)?"""
    ref = analog.doc.get("analog_of")
    if not isinstance(ref, str):
        return False
    path = os.path.normpath(os.path.join(analog.base_dir, ref))
    if not other.file.startswith("<") and os.path.realpath(path) == os.path.realpath(other.file):
        return True
    stem = os.path.splitext(os.path.basename(ref))[0]
    return stem == other.name or os.path.basename(ref) == os.path.basename(other.file)


class _Mapping:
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
    _scale(analog)
    _Mapping(analog, None)


def _scale(analog) -> tuple:
    from ..read.values import Values

    raw = analog.doc.get("scale") or {}
    if not isinstance(raw, dict):
        raise InputError("'scale' must be {across: S1, through: S2}", analog.doc.where("scale"))
    vals = Values(analog.parameters)
    out = []
    for k in ("across", "through"):
        if k in raw:
            q = vals.quantity(raw[k], raw.where(k), f"scale {k}")
            out.append(float(q.to_base_units().magnitude))
        else:
            out.append(1.0)
    for k in raw:
        if k not in ("across", "through"):
            raise InputError(f"scale: unknown key '{k}'", raw.where_key(k), "keys: across, through")
    return tuple(out)


def _scale_units(analog) -> dict:
    """The unit each `scale` entry was written with, or None for a bare number or no entry."""
    from ..read.values import Values

    raw = analog.doc.get("scale") or {}
    vals = Values(analog.parameters)
    out = {}
    for k in ("across", "through"):
        out[k] = None
        if isinstance(raw, dict) and k in raw:
            q = vals.quantity(raw[k], raw.where(k), f"scale {k}")
            if not q.dimensionless:
                out[k] = q.units
    return out


ANALOGIES = tuple(name for name, _ in KINDS[A].analog)   # mobility, impedance: the kind table's


def _analog_unit(sp, domain: str, analogy: str) -> str:
    """The unit of the probe that stands for source probe `sp` in `domain` under `analogy`:
    mobility keeps the kind (velocity <-> voltage, force <-> current), impedance swaps it
    (velocity <-> current, force <-> voltage), each with its integral and rate."""
    from ..model.library import domains

    letter, element = sp.ref.letter, bool(sp.ref.element)
    if KINDS[A].analog_of(analogy) != A:       # the analogy swaps across and through
        if letter in "xa":
            element = not element
        else:
            letter = "v" if letter == "f" else "f"
    return domains()[domain].probe_unit(letter, element)


def unit_warnings(net_a, net_b, pairs) -> list:
    """Messages for the pairs of `plan` whose units do not correspond.

    Without `analog_of`, probes pair by name and their units must be the same (f(C1) in N
    is no partner of i(C1) in A). With it, the analog's value times its `scale` entry (the
    source probe's kind picks it: across or through) must have the source probe's unit; a
    scale given as a bare number (or none) stands for the units of the analogy, mobility
    (m/s <-> V, N <-> A) or impedance (m/s <-> A, N <-> V), whichever explains more pairs.
    """
    from ..read.units import parse_unit

    def dim(unit):
        return parse_unit(unit).dimensionality

    b_is_analog = _is_analog_of(net_b, net_a)
    a_is_analog = not b_is_analog and _is_analog_of(net_a, net_b)
    out = []
    if not (b_is_analog or a_is_analog):
        for pa, pb, _ in pairs:
            if dim(pa.unit) != dim(pb.unit):
                out.append(f"probe {pa.text} [{pa.unit}] of {net_a.name} is paired by name with"
                           f" {pb.text} [{pb.unit}] of {net_b.name}, but their units differ and"
                           f" nothing relates them (give {net_b.name} 'analog_of:', 'map:' and"
                           " 'scale:' if it is an analog)")
        return out
    analog, source = (net_b, net_a) if b_is_analog else (net_a, net_b)
    scales = _scale_units(analog)
    rows = []   # (source probe, analog probe, scale key, analogies that explain the pair)
    for pa, pb, _ in pairs:
        sp, ap = (pa, pb) if b_is_analog else (pb, pa)
        key = "through" if sp.ref.letter == "f" or sp.ref.element else "across"
        us = scales[key]
        if us is not None:
            if dim(ap.unit) * us.dimensionality != dim(sp.unit):
                out.append(f"probe {sp.text} [{sp.unit}] of {source.name} is paired with"
                           f" {ap.text} [{ap.unit}] of {analog.name}, but {ap.unit} times"
                           f" scale {key} ({us:~}) is not {sp.unit}: their units do not correspond")
            continue
        if dim(ap.unit) == dim(sp.unit):
            continue
        fits = set() if sp.domain == ap.domain else {
            a for a in ANALOGIES if dim(_analog_unit(sp, ap.domain, a)) == dim(ap.unit)}
        rows.append((sp, ap, key, fits))
    if rows:
        best = max(ANALOGIES, key=lambda a: sum(a in r[3] for r in rows))
        for sp, ap, key, fits in rows:
            if best not in fits:
                want = _analog_unit(sp, ap.domain, best) if sp.domain != ap.domain else sp.unit
                out.append(f"probe {sp.text} [{sp.unit}] of {source.name} is paired with"
                           f" {ap.text} [{ap.unit}] of {analog.name}, but"
                           + (f" under the {best} analogy {sp.unit} stands for {want}"
                              if sp.domain != ap.domain else " the units differ")
                           + f" and scale {key} gives no unit: their units do not correspond")
    return out


def plan_units(net_a, net_b) -> list:
    """`unit_warnings` of the pairs that `plan` makes, without simulating."""
    return unit_warnings(net_a, net_b, plan(net_a, net_b)[0])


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

    b_is_analog = _is_analog_of(net_b, net_a)
    a_is_analog = not b_is_analog and _is_analog_of(net_a, net_b)
    pairs, unpaired = [], []
    if b_is_analog or a_is_analog:
        analog, source = (net_b, net_a) if b_is_analog else (net_a, net_b)
        mp = _Mapping(analog, source)
        s_across, s_through = _scale(analog)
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


def compare(net_a, net_b, tol: float = 1e-6, progress=None) -> Comparison:
    """Simulate both netlists on A's time grid and compare the paired probes.

    Parameters
    ----------
    net_a, net_b : Network
        A and B; when one says `analog_of:` the other, its probes pair through its `map:`
        and its values are scaled into the other's units (`plan`).
    tol : float
        A pair is ok when max |A − B| is at most `tol` times A's RMS.
    progress : callable, optional
        Called with the simulated time reached, by each of the two runs.

    Returns
    -------
    Comparison
        The pairs with their RMS values and differences, both signals on A's grid, the
        units, A's probes left unpaired and the pairs whose units do not correspond.

    Raises
    ------
    InputError
        No probe pairs, or neither netlist has a transient analysis.
    """
    import copy

    from ..engine.transient import simulate_transient

    pairs, unpaired = plan(net_a, net_b)
    warnings = unit_warnings(net_a, net_b, pairs)
    tr_a = net_a.analyses.get("transient")
    tr_b = net_b.analyses.get("transient")
    if tr_a is None and tr_b is None:
        raise InputError("neither netlist has a transient analysis to compare", net_a.where())
    grid_src = tr_a or tr_b
    runs = []
    for net, tr, probes in ((net_a, tr_a, [p[0] for p in pairs]), (net_b, tr_b, [p[1] for p in pairs])):
        t = copy.copy(tr or grid_src)
        t.stop, t.step, t.start = grid_src.stop, grid_src.step, grid_src.start
        t.rtol = min(x.rtol for x in (tr_a, tr_b) if x is not None)
        if tr is None:
            t.initial = []
        uniq = list({p.text: p for p in probes}.values())
        res = simulate_transient(net, t, uniq, progress)
        runs.append(res)
    ra, rb = runs
    A = np.array([ra[p[0].text] for p in pairs])
    B = np.array([rb[p[1].text] * p[2] for p in pairs])
    out = []
    for (pa, pb, f), a, b in zip(pairs, A, B):
        rms_a = float(np.sqrt(np.mean(a * a)))
        rms_b = float(np.sqrt(np.mean(b * b)))
        diff = float(np.max(np.abs(a - b))) if a.size else 0.0
        rel = diff / rms_a if rms_a > 0 else (0.0 if diff == 0 else float("inf"))
        out.append(Pair(pa.text, pb.text, f, rms_a, rms_b, diff, rel, bool(rel <= tol)))
    return Comparison(net_a.name, net_b.name, ra.t, out, A, B, [p[0].unit for p in pairs],
                      unpaired, tol, warnings)

