"""The `probes:` and `analyses:` sections, checked against the network they refer to."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..errors import InputError, Pos
from .initial import check_preload, read_initial
from .kinds import A
from .library import domains
from .probes import GROUND, ProbeRef, parse_probe
from ..read.spelling import suggest
from ..read.values import Values

ANALYSES = ("transient", "ac", "transfer_function", "modes", "operating_point")
TRANSIENT_KEYS = ("stop", "step", "start", "rtol", "atol", "method", "initial")
METHODS = ("auto", "dop853", "radau", "bdf", "lsoda", "radau5", "trapezoid")
MAX_POINTS = 100_000_000   # output times, whatever the probes (results.MAX_CELLS with one probe)


@dataclass(frozen=True)
class Probe:
    """A probe resolved on the network: what it measures, in which domain and unit."""

    ref: ProbeRef
    unit: str
    domain: str
    pos: Pos

    @property
    def text(self) -> str:
        return self.ref.text


@dataclass
class Transient:
    """A transient analysis: output grid, accuracy promise, initial state."""

    stop: float
    step: float
    start: float = 0.0
    rtol: float = 1e-6
    atol: float | None = None
    method: str = "auto"
    initial: list = field(default_factory=list)   # [(Probe, SI value, Pos)]
    pos: Pos | None = None
    modes: dict = field(default_factory=dict)     # switched element name -> its mode at start (B2)
    equilibrium: bool = False                     # start from the operating point (B3)

    def grid(self):
        """Output times: start, start+step, ... and stop itself, each the float nearest to the
        exact decimal start + i·step (so 10 us steps give 0.006, not 0.005999999999999999)."""
        return output_grid(self.start, self.step, self.stop)


def _decimal(x: float):
    """x as an integer over a power of ten from its shortest repr (15 significant digits, so
    a unit conversion's last-bit noise, 9.999999999999999e-06, reads as the 1e-05 meant)."""
    from fractions import Fraction

    f = Fraction(f"{x:.15g}")
    return f.numerator, f.denominator


def output_grid(start: float, step: float, stop: float):
    """start + i·step for i = 0, 1, ... while before stop (by more than 1e-9 of a step, the
    grid's own rounding), then stop; times computed as exact decimals, correctly rounded."""
    import numpy as np

    span = (stop - start) / step
    n = int(math.floor(span * (1 + 1e-15))) if span >= 1 else 0   # a step beyond the run: 0
    i = np.arange(n + 1, dtype=np.int64 if n < 2**62 else float)
    (s_num, s_den), (h_num, h_den) = _decimal(start), _decimal(step)
    den = math.lcm(s_den, h_den)
    big = abs(s_num * (den // s_den)) + abs(h_num * (den // h_den)) * max(n, 1)
    if den <= 10**22 and big < 2**53:   # (S + i·P)/D: exact integers, one correctly rounded division
        t = (s_num * (den // s_den) + i * (h_num * (den // h_den))) / float(den)
    else:
        t = start + step * i.astype(float)
    t = t[t < stop - 1e-9 * min(step, stop - start)]
    return np.append(t, stop)


def grid_points(start: float, step: float, stop: float) -> int:
    """How many times output_grid(start, step, stop) has, without making them (the grid's
    own count; for a grid too long to count exactly, an estimate)."""
    span = (stop - start) / step
    if span >= 1e15:
        return int(span) + 2
    if span < 1:
        return 2                                  # a step beyond the run: start and stop
    n = math.floor(span * (1 + 1e-15))
    return n + (1 if n >= span - 1e-9 else 2)    # stop on the grid, or after its last step


def snap(grid, points, ulps: float = 4.0):
    """The grid with every time within a few ulps of a breakpoint set exactly to it, so a
    sample on a jump is right-continuous whatever the rounding of either."""
    import numpy as np

    grid = np.array(grid, float)
    if not len(points) or not grid.size:
        return grid
    pts = np.sort(np.asarray(points, float))
    j = np.searchsorted(pts, grid)
    for jj in (np.clip(j - 1, 0, len(pts) - 1), np.clip(j, 0, len(pts) - 1)):
        near = np.abs(grid - pts[jj]) <= ulps * np.spacing(np.maximum(np.abs(grid), np.abs(pts[jj])))
        grid[near] = pts[jj][near]
    return grid


@dataclass
class Other:
    """An analysis of the frequency domain, kept as written (run by later stages)."""

    kind: str
    spec: dict
    pos: Pos


def resolve_probe(net, text, pos: Pos) -> Probe:
    """Parse probe text and check its nodes or element exist; returns a Probe with its unit."""
    try:
        ref = parse_probe(text)
    except ValueError as exc:
        hint = None
        if isinstance(text, str) and text.count("(") != text.count(")"):
            hint = 'in a YAML flow list a comma splits items: quote it, as in "v(a,b)"'
        raise InputError(str(exc), pos, hint) from None
    return resolve_ref(net, ref, pos)


def resolve_ref(net, ref: ProbeRef, pos: Pos) -> Probe:
    """A parsed probe checked against the network (its nodes, element or port exist, in the
    domain its symbol names); messages name `ref.text`, the probe as written, while the
    targets may be mapped (a controlled source's control inside a part)."""
    if len(ref.targets) == 1 and ref.targets[0] not in net.node_domain \
            and ref.targets[0] not in net.elements and "." in ref.targets[0]:
        ref = _port_ref(net, ref, pos)                                  # f(X.a), v(X.b)
    if ref.letter in "xa" and len(ref.targets) == 1 and ref.targets[0] not in net.node_domain \
            and ref.targets[0] in net.elements:
        ref = replace(ref, element=True)                                # x(E), a(E)
    if ref.is_node:
        doms = set()
        for n in ref.targets:
            if n == GROUND:
                continue
            if n not in net.node_domain:
                if n in net.elements:
                    _element_not_node(net, ref, n, pos)
                raise InputError(f"probe {ref.text}: no node '{n}'", pos,
                                 did_you_mean(n, net.nodes, "nodes"))
            doms.add(net.node_domain[n])
        if len(doms) > 1:
            raise InputError(f"probe {ref.text}: the nodes are in different domains", pos)
        if not doms and ref.alias and ref.alias not in net.node_domain.values():
            raise InputError(f"probe {ref.text}: '{ref.text.split('(')[0].strip()}' is a"
                             f" {ref.alias} symbol, and the network has no {ref.alias} node", pos)
        dom = doms.pop() if doms else (ref.alias or next(iter(net.node_domain.values())))
    else:
        el = net.elements.get(ref.targets[0])
        if el is None:
            if ref.targets[0] in net.node_domain:
                _node_not_element(net, ref, ref.targets[0], pos)
            raise InputError(f"probe {ref.text}: no element '{ref.targets[0]}'", pos,
                             did_you_mean(ref.targets[0], net.elements, "elements"))
        ports = el.etype.ports
        if len(ports) != 1 and ref.port is None:
            if not ports:
                raise InputError(f"probe {ref.text}: {el.name} is a {el.etype.name}, which has no"
                                 " through variable of its own", pos)
            names = " or ".join(f"{ref.text.split('(')[0].strip()}({el.name}.{pt.name})"
                                for pt in ports)
            raise InputError(f"probe {ref.text}: {el.name} is a {el.etype.name} with ports"
                             f" {', '.join(pt.name for pt in ports)}; name the port", pos,
                             f"write {names}")
        if ref.letter == "a" and el.kind == A:
            raise InputError(f"probe {ref.text}: the rate of a {el.etype.name}'s through variable"
                             " needs the second derivative of its across variable; not available", pos)
        dom = ports[ref.port or 0].domain
    if ref.alias and ref.alias != dom:
        _alias_error(ref, dom, pos)
    return Probe(ref, domains()[dom].probe_unit(ref.letter, ref.element), dom, pos)


def did_you_mean(name: str, names, what: str, most: int = 12) -> str | None:
    """A did-you-mean hint, or (short names seldom have a close spelling) the names
    themselves when there are few of them."""
    hint = suggest(name, names, fold=True)
    if hint is None and len(names) <= most:
        hint = f"{what}: " + ", ".join(map(str, names)) if names else None
    return hint


def _symbol(ref: ProbeRef) -> str:
    """The probe's letter or symbol as written (`tau` of `tau(M.b)`)."""
    return ref.text.split("(", 1)[0].strip()


def _element_not_node(net, ref: ProbeRef, name: str, pos: Pos):
    """v(E), w(E): an across probe given an element's name."""
    el, sym = net.elements[name], _symbol(ref)
    ports = [f"{sym}({name}.{pt.name})" for pt in el.etype.ports] if len(el.etype.ports) > 1 \
        else [f"{sym}({', '.join(el.nodes)})"] if el.nodes else []
    raise InputError(f"probe {ref.text}: '{name}' is an element ({el.etype.name}), and"
                     f" {sym}(...) reads the across variable of nodes", pos,
                     f"write {' or '.join(ports)} for the across of {name}" if ports else None)


def _node_not_element(net, ref: ProbeRef, node: str, pos: Pos):
    """f(node), tau(node): a through probe given a node's name (the elements on it listed)."""
    dom = net.node_domain[node]
    sym = _symbol(ref)
    own = domains()[dom].through.get("symbol") or "f"
    on = []
    for e in net.elements.values():
        if node in e.nodes and len(e.etype.ports) == 1:
            on.append(f"{own}({e.name})")
            if len(on) == 4:
                break
    other = f"; '{sym}' is a {ref.alias} symbol" if ref.alias and ref.alias != dom else ""
    across = domains()[dom].across.get("symbol") or "v"
    hint = " or ".join(on) + " for the through variable of an element on it, or " if on else ""
    raise InputError(f"probe {ref.text}: '{node}' is a {dom} node, and {sym}(...) reads the"
                     f" through variable of an element{other}", pos,
                     f"write {hint}{across}({node}) for its across")


def _port_ref(net, ref: ProbeRef, pos: Pos) -> ProbeRef:
    """A probe of a port of a multi-port element (a coupler), ``X.a``: f, x and a read the
    port's through variable (as of a one-port element), v its across (the difference of its
    two nodes); a domain's own symbol must be of the port's domain. Returned unchanged when
    X is not a multi-port element."""
    name, _, port = ref.targets[0].rpartition(".")
    el = net.elements.get(name)
    if el is None or len(el.etype.ports) < 2:
        return ref
    names = [pt.name for pt in el.etype.ports]
    if port not in names:
        raise InputError(f"probe {ref.text}: {el.name} ({el.etype.name}) has no port '{port}'",
                         pos, suggest(port, names, fold=True) or "ports: " + ", ".join(names))
    k = names.index(port)
    dom = el.etype.ports[k].domain
    if ref.alias and ref.alias != dom:
        _alias_error(ref, dom, pos, f"port {port} of {el.name} (a {el.etype.name})", ref.targets)
    if ref.letter == "v":
        a, b = el.nodes[2 * k: 2 * k + 2]
        return replace(ref, targets=(a, b))
    return replace(ref, targets=(name,), port=k)


def _alias_error(ref: ProbeRef, dom: str, pos: Pos, what: str = "", targets=None):
    """A domain's own symbol written on a node, element or port (`what`) of another domain."""
    generic = {"v": "across", "f": "through", "x": "integral", "a": "rate"}[ref.letter]
    own = getattr(domains()[dom], generic).get("symbol") or ref.letter
    what = what or ("element" if ref.letter == "f" or ref.element else "node") + f" '{ref.targets[0]}'"
    raise InputError(f"probe {ref.text}: '{_symbol(ref)}' is a {ref.alias} symbol, but {what}"
                     f" is {dom}", pos, f"write {own}({', '.join(targets or ref.targets)})")


def parse_probes(net, override=None) -> list:
    """The netlist's probes (or `override`); default: v of every non-ground node."""
    doc = net.doc
    if override:
        items = [(p, Pos("<command line>")) for p in override]
    elif doc.get("probes") is not None:
        raw = doc["probes"]
        if not isinstance(raw, list):
            raise InputError("'probes' must be a list such as [v(body), f(K1)]", doc.where("probes"))
        items = [(p, raw.where(i)) for i, p in enumerate(raw)]
    else:
        items = [(f"v({n})", net.doc.pos) for n in net.nodes]
    out, seen = [], set()
    for text, pos in items:
        pr = resolve_probe(net, text, pos)
        if pr.text in seen:
            raise InputError(f"probe {pr.text} is listed twice", pos)
        seen.add(pr.text)
        out.append(pr)
    return out


def parse_analyses(net) -> dict:
    """Each analysis of `analyses:`, validated."""
    doc = net.doc
    raw = doc.get("analyses")
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise InputError("'analyses' must be a mapping such as {transient: {stop: 6 s, step: 1 ms}}",
                         doc.where("analyses"))
    out = {}
    for k, spec in raw.items():
        if k not in ANALYSES:
            raise InputError(f"unknown analysis '{k}'", raw.where_key(k),
                             suggest(k, ANALYSES) or "analyses: " + ", ".join(ANALYSES))
        if spec is None or spec is True:
            spec = {}
        if not isinstance(spec, dict):
            raise InputError(f"analysis {k}: expected a mapping of its fields", raw.where(k))
        pos = raw.where(k)
        if k == "operating_point" and spec:
            first = next(iter(spec))
            raise InputError(f"analysis operating_point: unknown field '{first}' (it takes none)",
                             spec.where_key(first), "write operating_point: {}")
        out[k] = _transient(net, spec, pos) if k == "transient" else Other(k, spec, pos)
    return out


def _transient(net, spec, pos) -> Transient:
    vals = Values(net.parameters)
    for k in spec:
        if k not in TRANSIENT_KEYS:
            raise InputError(f"transient: unknown field '{k}'", spec.where_key(k),
                             suggest(k, TRANSIENT_KEYS) or "fields: " + ", ".join(TRANSIENT_KEYS))
    if "stop" not in spec:
        raise InputError("transient: missing 'stop' (the end time, e.g. stop: 6 s)", pos)
    w = spec.where
    stop = vals.si(spec["stop"], w("stop"), "transient stop", "s", positive=True)
    start = vals.si(spec.get("start", 0), w("start"), "transient start", "s", nonnegative=True)
    if start >= stop:
        raise InputError(f"transient: start ({start:g} s) must be before stop ({stop:g} s)", w("start"))
    step = (vals.si(spec["step"], w("step"), "transient step", "s", positive=True)
            if "step" in spec else (stop - start) / 1000)
    if not step > 0 or not math.isfinite((stop - start) / step):
        raise InputError(f"transient: a run of {stop - start:g} s is too short to divide into"
                         " output steps", w("stop"), "give the times in a unit that suits them")
    from .results import MAX_CELLS, check_size

    span = (stop - start) / step
    too_big = span < 1e15 and check_size(grid_points(start, step, stop), len(net.probes))
    if too_big:
        fit = MAX_CELLS // (len(net.probes) + 1) - 1      # steps that fit
        least = (stop - start) / max(fit, 1)
        unit = 10.0 ** (math.floor(math.log10(least)) - 2)
        raise InputError(f"transient: {too_big}", w("step"),
                         f"use a step of at least {math.ceil(least / unit) * unit:.3g} s, or fewer probes")
    if span > MAX_POINTS:
        raise InputError(f"transient: {span:.3g} output points is too many"
                         f" (at most {MAX_POINTS:.3g})", w("step"), "use a larger step")
    rtol = vals.si(spec.get("rtol", 1e-6), w("rtol"), "transient rtol", "", positive=True)
    if not 1e-13 <= rtol <= 0.1:
        raise InputError(f"transient: rtol {rtol:g} is outside 1e-13 ... 0.1", w("rtol"))
    atol = None
    if "atol" in spec:
        atol = vals.si(spec["atol"], w("atol"), "transient atol", "", positive=True)
    method = spec.get("method", "auto")
    if method not in METHODS:
        raise InputError(f"transient: unknown method '{method}'", w("method"),
                         suggest(method, METHODS) or "methods: " + ", ".join(METHODS))
    tr = Transient(stop, step, start, rtol, atol, method, [], pos)
    read_initial(net, tr, spec, vals, resolve_probe)
    check_preload(net, tr)
    return tr
