"""`netsim compare`: two netlists simulated on one time grid, their probes paired and checked.

The probes pair as `netsim.analogies.pairing.plan` pairs them (through `analog_of:`, `map:`
and `scale:`, else by name), their units are checked by `netsim.analogies.pair_units`. Each
pair reports both RMS values, the largest difference and that difference relative to A's
RMS. `resolve_name` finds a netlist by its name, as the contract's commands take it.
"""
from __future__ import annotations

import glob
import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..tables import table_text
from .pair_units import unit_warnings
from .pairing import plan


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

