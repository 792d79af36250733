"""Probe syntax: `v(node)`, `x(node)`, `a(node)`, `f(element)`/`i(element)` and differences `v(a,b)`.

The generic letters work in every domain. Each domain file's own symbols (`w`, `phi`,
`alpha`, `tau` of rotational; `p`, `q` of hydraulic; `T`, `heat` of thermal) are aliases
of them for nodes and elements of that domain only: the alias is read here, the domain it
belongs to kept in `ProbeRef.alias` and checked against the network (`analyses`).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

GROUND_NAMES = ("ground", "gnd", "0")   # in any letter case: GND, Ground, ...
GROUND = "ground"

_PROBE = re.compile(r"^\s*([vxafi])\s*\(\s*([^,()]+?)\s*(?:,\s*([^,()]+?)\s*)?\)\s*$")
_ALIASED = re.compile(r"^\s*([A-Za-z]+)\s*\(\s*([^,()]+?)\s*(?:,\s*([^,()]+?)\s*)?\)\s*$")
_GENERIC = {"across": "v", "through": "f", "integral": "x", "rate": "a"}


def aliases() -> dict:
    """symbol -> (generic letter, domain) for every domain symbol of the library that is not
    itself a generic letter (`w` -> ("v", "rotational"), `heat` -> ("f", "thermal"), ...);
    worked out once per reading of the library."""
    global _ALIASES
    from .library import domains

    doms = domains()
    if _ALIASES is None or _ALIASES[0] is not doms:
        out = {}
        for dom in doms.values():
            for var, letter in _GENERIC.items():
                sym = getattr(dom, var).get("symbol")
                if sym and sym not in "vxafi":
                    out[str(sym)] = (letter, dom.name)
        _ALIASES = (doms, out)
    return _ALIASES[1]


_ALIASES = None


def is_ground(text: str) -> bool:
    """True for a name of the reference node: `0`, or `ground` / `gnd` in any letter case
    (SPICE users write GND; a Ground that silently made a new, floating node would be worse)."""
    return text == "0" or (len(text) in (3, 6) and text.lower() in ("gnd", "ground"))


def canonical_node(name) -> str:
    """A node's canonical name: YAML integers become their decimal text; ground aliases
    (`0`, and `ground`/`gnd` in any case) are `ground`."""
    if isinstance(name, bool):
        raise ValueError("a node name cannot be true/false")
    try:
        text = str(name).strip()
    except ValueError:          # an integer beyond Python's int-to-text limit
        text = hex(name)
    return GROUND if is_ground(text) else text


@dataclass(frozen=True)
class ProbeRef:
    """A parsed probe: its letter (v, x, a, f), and its nodes or element, as written."""

    text: str
    letter: str                    # 'v', 'x', 'a' (node probes) or 'f' (element; i is f)
    targets: tuple                 # (node,) / (node_a, node_b) / (element,)
    element: bool = False          # x(E) / a(E): integral / rate of E's through variable
    alias: str = ""                # the domain whose own symbol was written (w: rotational)
    port: int | None = None        # f/x/a of a multi-port element: which port (X.b: 1)

    @property
    def is_node(self) -> bool:
        """True for a probe of nodes (v, x, a of a node or a difference)."""
        return self.letter in "vxa" and not self.element


def parse_probe(text) -> ProbeRef:
    """Parse probe text; raises ValueError with a message a student can act on."""
    if not isinstance(text, str):
        raise ValueError(f"a probe is written like v(node) or f(element), not {text!r}")
    m = _PROBE.match(text)
    if m:
        letter = "f" if m.group(1) == "i" else m.group(1)
        return _ref(text, m, letter, "", "f(...) and i(...) take")
    m = _ALIASED.match(text)
    known = aliases().get(m.group(1)) if m else None
    if known is None:
        raise ValueError(
            f"cannot read probe '{text}': write v(node), x(node), a(node), f(element),"
            " i(element) or a difference such as v(a,b)")
    letter, domain = known
    return _ref(text, m, letter, domain, f"{m.group(1)}(...) takes")


def _ref(text: str, m, letter: str, alias: str, takes: str) -> ProbeRef:
    """The ProbeRef of a matched probe: `letter` the generic one, `alias` the domain whose own
    symbol was written ('' for a generic letter); `takes` names the letter in the error of an
    element probe given two names."""
    first, second = m.group(2), m.group(3)
    if letter == "f":
        if second is not None:
            raise ValueError(f"probe '{text}': {takes} one element name")
        return ProbeRef(text.strip(), "f", (first,), alias=alias)
    nodes = (canonical_node(first),) if second is None else (canonical_node(first), canonical_node(second))
    return ProbeRef(text.strip(), letter, nodes, alias=alias)


def probe_pattern() -> str:
    """The JSON-Schema pattern of a probe's text: a generic letter or a domain's own symbol,
    then parentheses (what `parse_probe` reads; the schema checks only this shape)."""
    symbols = "|".join(sorted(aliases(), key=lambda s: (-len(s), s)))
    return r"^\s*(?:[vxafi]" + (f"|{symbols}" if symbols else "") + r")\s*\(.*\)\s*$"
