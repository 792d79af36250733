"""An ngspice deck of an electrical network (`netsim spice`): its elements, couplers and
controlled sources, its transient and ac analyses and its probes, node names kept.

- R, L, C, V, I from the kinds D, T, C-like A, across and through sources (values = the
  kind's coefficient p, written with every digit); K for a mutual inductance.
- Controlled sources: E (across, controlled by an across probe), H (across, by a through
  probe), G (through, by an across probe), F (through, by a through probe). SPICE's H and F
  read the current of a voltage source: a control by any other element's current gets a
  0 V sense source in series with that element (said in a comment).
- An ideal transformer, v(a) = n·v(b), i(b) = −n·i(a): an E on port a (behind a 0 V sense
  source) and an F on port b reading it. A gyrator, i(a) = g·v(b), i(b) = −g·v(a): two Gs.
- Waveforms: `netsim.report.spice_waves` (exact DC/PULSE/SIN/PWL, or a sampled PWL).
- `.tran STEP STOP START TMAX uic` (netsim starts at rest, or from `initial`: `.ic` and IC=),
  `.ac dec N F1 F2` with `AC 1` on the ac input, `.save` of the probes SPICE can name, and a
  `.control` block writing them with `wrdata` (one file per analysis).
- Names: an element keeps its name when it starts with its SPICE letter (R1, Rload), else
  gets the letter in front (a resistor B1 is RB1); ground is 0; a name SPICE cannot take
  (a space, a parenthesis, or the same name in another letter case: SPICE ignores case) is
  changed; a comment maps every changed name.

This floor imports the model (element kinds, probes) and, for ac, the analysis floor (the
band); converting a mechanical network first is `electrical` (the analogies floor).
"""
from __future__ import annotations

import re

from ..errors import InputError
from ..model.probes import GROUND
from .spice_waves import EDGE, num

OPTIONS = {"reltol": None, "abstol": 1e-15, "vntol": 1e-12, "chgtol": 1e-20}
RELTOL_FLOOR = 1e-7     # ngspice's reltol: netsim's rtol, not below this (as netsim's tests run it)
# A sampled PWL's tolerance: the netlist's rtol, not below this. ngspice scans a PWL's points
# from the first at every time step: rail2dof's crank-slider over 6 s needs 22 thousand
# points at 1e-6 (ngspice 66 s at TMAX 0.1 ms) and 700 thousand at the netlist's 1e-9 (hours).
PWL_RTOL_FLOOR = 1e-6
_BAD = re.compile(r"[^A-Za-z0-9_.:+\-\[\]<>]")


def electrical(net, analogy: str = "mobility", scale=1.0, domains=None):
    """`net` itself when it is electrical, else its analog (`netsim.analogies.dual.build`:
    `scale` a number or {domain: S}, `domains` those to convert), loaded.

    Raises
    ------
    InputError
        A network the dual cannot convert (its message).
    """
    if set(net.node_domain.values()) <= {"electrical"}:
        return net
    from ..analogies.dual import build, write
    from ..model.netlist import loads

    d = build(net, analogy, scale, domains=domains)
    return loads(write(d, None), file=f"<{analogy} analog of {net.name}>")


class _Names:
    """SPICE names: unique without letter case, free of characters SPICE splits at."""

    def __init__(self):
        self.taken, self.changed = set(), []

    def get(self, name: str, letter: str = "", what: str = "element") -> str:
        """A SPICE name for netsim `name` (its letter first when given); records changes."""
        s = _BAD.sub("_", name)
        if letter and not s[:1].upper() == letter:
            s = letter + s
        base, k = s, 1
        while s.lower() in self.taken:
            k += 1
            s = f"{base}_{k}"
        self.taken.add(s.lower())
        if s != name:
            self.changed.append((what, name, s))
        return s


class _Deck:
    """The deck being written: element lines, sense sources, saved vectors, notes."""

    def __init__(self, net):
        self.net = net
        self.names = _Names()             # elements
        self.node_names = _Names()        # nodes: SPICE keeps them apart from elements
        self.node_names.taken.add("0")
        self.node = {GROUND: "0"}
        for n in net.nodes:
            self.node[n] = self.node_names.get(n, what="node")
        self.elem = {}            # netsim name -> SPICE name of the element (or coupler's E/G)
        self.sense = {}           # (element, port) -> 0 V sense source name
        self.lines, self.notes = [], []

    def n(self, node) -> str:
        return self.node[node]


def deck(net, *, tmax: float | None = None, pwl_rtol: float | None = None,
         data: str | None = "", options: dict | bool | None = None, uic: bool = True,
         save: bool = True) -> str:
    """The ngspice deck of electrical network `net`.

    Parameters
    ----------
    net : Network
        An electrical network (`electrical` converts another one first).
    tmax : float, optional
        ngspice's largest time step TMAX (default a tenth of the transient's output step, so
        that ngspice's output, linearly interpolated, follows the solution between netsim's
        samples: at TMAX = step that interpolation alone costs 3e-4 of peak on rlc_series);
        0 writes none (ngspice's own default).
    pwl_rtol : float, optional
        The tolerance of a sampled PWL, times the waveform's peak (default the transient's
        rtol, not below PWL_RTOL_FLOOR).
    data : str or None
        The stem of the files `wrdata` writes (``STEM_tran.txt``, ``STEM_ac.txt``; default
        the netlist's name); None writes no `.control` block.
    options : dict or False, optional
        `.options` beside the defaults (reltol = the transient's rtol, not below 1e-7;
        abstol 1e-15, vntol 1e-12, chgtol 1e-20); False writes none (ngspice's defaults).
    uic : bool
        Start the transient from rest (or `initial`), as netsim does (default), not from
        ngspice's operating point.
    save : bool
        Write a `.save` line of the probes (ngspice then keeps only them).

    Returns
    -------
    str
        The deck, ending with ``.end`` and a newline.

    Raises
    ------
    InputError
        A network that is not electrical, or an element, probe or initial value SPICE has no
        way to write.
    """
    doms = set(net.node_domain.values())
    if not doms <= {"electrical"}:
        raise InputError(f"spice: {net.name} is not electrical ({', '.join(sorted(doms))}):"
                         " write its analog first", net.where(), "netsim spice --analogy mobility")
    from .spice_parts import ac_setup, analyses, elements, probes

    d = _Deck(net)
    ac_setup(d)
    tr = net.analyses.get("transient")
    stop = tr.stop if tr is not None else 1.0
    rtol = pwl_rtol if pwl_rtol is not None else max(tr.rtol if tr is not None else 1e-6,
                                                      PWL_RTOL_FLOOR)
    if tr is None:
        big = stop
    elif tmax is None:
        big = tr.step / 10
    else:
        big = tmax or min(tr.step, (tr.stop - tr.start) / 50)   # 0: ngspice's own TMAX
    d.edge = EDGE * big
    elements(d, stop, rtol)
    saved, lost = probes(d)
    if getattr(d, "ac_probes", None) is not None:
        d.ac_saved, ac_lost = probes(d, d.ac_probes)
        lost += [x for x in ac_lost if x not in lost]
        saved_all = saved + [x for x in d.ac_saved if x not in saved]
    else:
        saved_all = saved
    tail = analyses(d, tr, tmax, saved, data if data != "" else net.name, uic, save)
    opts = dict(OPTIONS, reltol=max(tr.rtol if tr is not None else 1e-6, RELTOL_FLOOR))
    opts.update(options or {})
    if options is False:
        opts = {}
    head = [f"* {net.name}: {net.title} (written by netsim spice)".replace("\n", " ")]
    head += [f"* {what} {old!r} is {new}" for what, old, new in
             d.node_names.changed + d.names.changed]
    head += ["* ground is node 0"] if any(
        GROUND in e.nodes for e in net.elements.values()) else []
    head += [f"* {note}" for note in d.notes]
    head += [f"* probe {p} is {vec}" for p, vec in saved_all if vec != p]
    head += [f"* probe {p} is not saved: {why}" for p, why in lost]
    out = head + d.lines
    if opts:
        out.append(".options " + " ".join(f"{k}={num(v)}" for k, v in opts.items()))
    out += tail
    out += [".end", ""]
    return "\n".join(out)

