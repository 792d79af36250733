"""The parts of an ngspice deck (`netsim.report.spice`): element lines, probes as SPICE
vectors, and the analysis and output lines. Each function adds to the `_Deck` it is given."""
from __future__ import annotations

from ..errors import InputError
from ..model import kinds as K
from .spice_waves import num, source_value

LETTER = {K.A: "C", K.T: "L", K.D: "R", K.ACROSS_SOURCE: "V", K.THROUGH_SOURCE: "I",
          K.MUTUAL: "K"}      # the SPICE letter of each one-element kind
BRANCH = (K.T, K.ACROSS_SOURCE, K.CONTROLLED_ACROSS)   # kinds whose current ngspice names i(X)
PORT = "ab"            # a coupler's port names, as netsim writes them in probes (X.a, X.b)


def _drive(el):
    """The source's drive: its waveform, with its type's derivative applied."""
    from ..model.waveforms import Derived

    d = el.etype.derivative
    return Derived(el.waveform, derivative=d) if d else el.waveform


def _senses(d) -> set:
    """(element, port) pairs that get a 0 V sense source: every current a controlled source
    reads but an independent voltage source's (H and F read only those), and every current
    an ac output asks of an element without a branch current (ngspice's ac keeps no device
    currents such as @r1[i])."""
    net = d.net
    out = set()
    for el in net.elements.values():
        ctrl = el.control
        if ctrl is None or ctrl.ref.letter != "f":
            continue
        x = net.elements[ctrl.ref.targets[0]]
        if x.kind != K.ACROSS_SOURCE:
            out.add((x.name, ctrl.ref.port or 0))
    for pr in getattr(d, "ac_probes", None) or ():
        if pr.ref.letter == "f":
            x = net.elements[pr.ref.targets[0]]
            if x.kind not in BRANCH or len(x.etype.ports) > 1:
                out.add((x.name, pr.ref.port or 0))
    return out


def _initial(net) -> dict:
    """The transient's initial values, by probe text (SI)."""
    tr = net.analyses.get("transient")
    return {pr.text: (pr, v, pos) for pr, v, pos in (tr.initial if tr is not None else ())}


def elements(d, stop: float, rtol: float) -> None:
    """Every element's line(s), in netlist order; sense sources where a control needs them."""
    net = d.net
    sensed = _senses(d)
    for el in net.elements.values():   # names first: a control may name a later element
        k = el.kind
        if k in (K.TRANSFORMER, K.GYRATOR):
            d.elem[el.name] = d.names.get(el.name, "E" if k == K.TRANSFORMER else "G")
        elif k in (K.CONTROLLED_ACROSS, K.CONTROLLED_THROUGH):
            cur = el.control.ref.letter == "f"
            letter = {(K.CONTROLLED_ACROSS, False): "E", (K.CONTROLLED_ACROSS, True): "H",
                      (K.CONTROLLED_THROUGH, False): "G", (K.CONTROLLED_THROUGH, True): "F"}[k, cur]
            d.elem[el.name] = d.names.get(el.name, letter)
        else:
            if k not in LETTER:
                raise InputError(f"spice: element {el.name}: SPICE has no {el.etype.name}"
                                 f" ({k})", el.pos)
            d.elem[el.name] = d.names.get(el.name, LETTER[k])
    for (x, port) in sorted(sensed):
        d.sense[x, port] = d.names.get(f"Vsense_{x}" + (f"_{PORT[port]}" if _multi(net, x) else ""), "V")
    init = _initial(net)
    ac_input = getattr(d, "ac_input", None)
    for el in net.elements.values():
        nodes = _port_nodes(d, el, sensed)
        name = d.elem[el.name]
        k = el.kind
        if k in (K.A, K.T, K.D):
            line = f"{name} {nodes[0]} {nodes[1]} {num(el.p)}"
            ic = _ic(net, el, init)
            d.lines.append(line + (f" IC={num(ic)}" if ic is not None else ""))
        elif k in (K.ACROSS_SOURCE, K.THROUGH_SOURCE):
            value, note = source_value(_drive(el), stop, rtol, d.edge)
            if note:
                d.notes.append(f"{name}: {note}")
            ac = " AC 1" if ac_input == el.name else ""
            d.lines.append(f"{name} {nodes[0]} {nodes[1]} {value}{ac}")
        elif k in (K.CONTROLLED_ACROSS, K.CONTROLLED_THROUGH):
            d.lines.append(f"{name} {nodes[0]} {nodes[1]} {_control(d, el)} {num(el.p)}")
        elif k == K.TRANSFORMER:
            _transformer(d, el, nodes, name)
        elif k == K.GYRATOR:
            a = f"{nodes[0]} {nodes[1]}"
            b = f"{nodes[2]} {nodes[3]}"
            gb = d.names.get(name + "_b", "G")
            d.lines += [f"* {el.name} (gyrator, g = {el.p:g}): i(a) = g v(b) by {name},"
                        f" i(b) = -g v(a) by {gb}",
                        f"{name} {a} {b} {num(el.p)}", f"{gb} {b} {a} {num(-el.p)}"]
            d.elem[el.name, 1] = gb
        elif k == K.MUTUAL:
            l1, l2 = (d.elem[n] for n in el.coupled)
            d.lines.append(f"{name} {l1} {l2} {num(el.p)}")


def _multi(net, x) -> bool:
    return len(net.elements[x].etype.ports) > 1


def _port_nodes(d, el, sensed) -> list:
    """The element's SPICE nodes; a sensed port's first node moved behind its sense source."""
    out = [d.n(x) for x in el.nodes]
    for port in range(len(el.etype.ports)):
        if (el.name, port) in sensed:
            vs = d.sense[el.name, port]
            inner = d.node_names.get(f"{vs}_node", what="node")
            d.node[inner] = inner
            d.lines.append(f"* {vs}: a 0 V source sensing the current of {el.name}"
                           f"{'.' + PORT[port] if _multi(d.net, el.name) else ''} (SPICE's H and F"
                           " read only a voltage source's current)")
            d.lines.append(f"{vs} {out[2 * port]} {inner} 0")
            out[2 * port] = inner
    return out


def _control(d, el) -> str:
    """The control of E/G (its two nodes) or H/F (the voltage source whose current it reads)."""
    ref = el.control.ref
    if ref.letter == "v":
        a = d.n(ref.targets[0])
        b = d.n(ref.targets[1]) if len(ref.targets) > 1 else "0"
        return f"{a} {b}"
    if ref.letter == "f":
        x, port = ref.targets[0], ref.port or 0
        return d.sense.get((x, port)) or d.elem[x]
    raise InputError(f"spice: element {el.name}: SPICE's controlled sources read a voltage or a"
                     f" current, not {ref.text}", el.pos)


def _transformer(d, el, nodes, name) -> None:
    """An ideal transformer: a 0 V sense source and E on port a, F on port b."""
    vs = d.sense.get((el.name, 0))
    ap, an, bp, bn = nodes
    f = d.names.get(f"F{el.name}", "F")
    d.lines.append(f"* {el.name} (transformer, n = {el.p:g}): v(a) = n v(b) by {name},"
                   f" i(b) = -n i(a) by {f} reading the 0 V source {vs or 'Vsense_' + el.name + '_a'}")
    if vs is None:   # the F needs port a's current: a sense source of its own
        vs = d.names.get(f"Vsense_{el.name}_a", "V")
        inner = d.node_names.get(f"{vs}_node", what="node")
        d.node[inner] = inner
        d.lines.append(f"{vs} {ap} {inner} 0")
        ap = inner
        d.sense[el.name, 0] = vs
    d.lines += [f"{name} {ap} {an} {bp} {bn} {num(el.p)}", f"{f} {bp} {bn} {vs} {num(-el.p)}"]
    d.elem[el.name, 1] = f


def _ic(net, el, init):
    """An initial value SPICE puts on the element: f(L) (IC= current) or v(a,b) across a C."""
    for text, (pr, v, pos) in init.items():
        ref = pr.ref
        if el.kind == K.T and ref.letter == "f" and ref.targets == (el.name,):
            return v
        if el.kind == K.A and ref.letter == "v" and len(ref.targets) == 2:
            if tuple(ref.targets) == tuple(el.nodes):
                return v
            if tuple(ref.targets) == tuple(el.nodes[::-1]):
                return -v
    return None


def probes(d, which=None) -> tuple:
    """The probes (default the netlist's) as ngspice vectors: [(probe text, vector)], and
    [(probe text, why not)]."""
    net = d.net
    saved, lost = [], []
    for pr in net.probes if which is None else which:
        ref = pr.ref
        if ref.letter == "v":
            a = d.n(ref.targets[0])
            vec = f"v({a})" if len(ref.targets) == 1 else f"v({a},{d.n(ref.targets[1])})"
            if a == "0" and len(ref.targets) == 1:
                lost.append((pr.text, "it is ground"))
                continue
            saved.append((pr.text, vec))
        elif ref.letter == "f":
            vec = _current(d, net.elements[ref.targets[0]], ref.port or 0)
            saved.append((pr.text, vec))
        else:
            what = "an integral" if ref.letter == "x" else "a time derivative"
            lost.append((pr.text, f"{what} (ngspice's integ()/deriv() of a saved vector, in .control)"))
    return saved, lost


def _current(d, el, port: int) -> str:
    """The ngspice vector of an element port's through variable (p to n through it)."""
    k = el.kind
    if (el.name, port) in d.sense:
        return f"i({d.sense[el.name, port]})"
    if k in (K.TRANSFORMER, K.GYRATOR):
        name = d.elem[el.name, 1] if port else d.elem[el.name]
        return f"@{name.lower()}[i]"
    name = d.elem[el.name]
    if k in BRANCH:
        return f"i({name})"
    if k == K.THROUGH_SOURCE:
        return f"@{name.lower()}[current]"
    return f"@{name.lower()}[i]"


def analyses(d, tr, tmax, saved, stem, uic=True, save=True) -> list:
    """`.ic`, `.save`, `.tran`, `.ac` and the `.control` block (None stem: no block)."""
    net = d.net
    out = []
    for text, (pr, v, pos) in _initial(net).items():
        ref = pr.ref
        if ref.letter == "v" and len(ref.targets) == 1:
            out.append(f".ic v({d.n(ref.targets[0])})={num(v)}")
        elif ref.letter == "f" or (ref.letter == "v" and len(ref.targets) == 2):
            continue   # IC= on the element
        else:
            raise InputError(f"spice: initial {text}: SPICE sets node voltages and inductor"
                             " currents only", pos)
    vecs = [v for _, v in saved]
    ac_vecs = [v for _, v in getattr(d, "ac_saved", [])]
    if (vecs or ac_vecs) and save:
        out.append(".save " + " ".join(dict.fromkeys(vecs + ac_vecs)))
    runs = []
    if tr is not None:
        step = tr.step
        big = tmax if tmax is not None else step / 10
        start = "from rest or `initial` (uic)" if uic else "from ngspice's operating point"
        out.append(f"* transient: output every {step:g} s, "
                   + (f"ngspice's largest step TMAX = {big:g} s, " if big else "") + start)
        line = f".tran {num(step)} {num(tr.stop)}"
        if big or tr.start:
            line += f" {num(tr.start)}"
        if big:
            line += f" {num(big)}"
        out.append(line + (" uic" if uic else ""))
        runs.append("tran")
    ac = getattr(d, "ac_line", None)
    if ac:
        out += ac
        runs.append("ac")
    written = {"tran": vecs, "ac": ac_vecs}
    if stem is None or not any(written[an] for an in runs):
        return out
    out += [".control", "set wr_singlescale", "set wr_vecnames", "set numdgt=15", "run"]
    for an in runs:
        if written[an]:
            out.append(f"setplot {an}1")
            out.append(f"wrdata {stem}_{an}.txt {' '.join(dict.fromkeys(written[an]))}")
    out += [".endc"]
    return out


def ac_setup(d) -> None:
    """The ac analysis, if any: its input source (`AC 1` on it) and its `.ac dec` line."""
    import math

    net = d.net
    an = net.analyses.get("ac")
    if an is None:
        return
    from ..analysis.drive import pick_source
    from ..analysis.responses import ac_grid
    from ..model.freq_spec import ac_outputs, source_name, where

    spec, pos = an.spec, an.pos
    name = source_name(spec, "input", "ac") if spec.get("input") is not None else None
    src, _ = pick_source(net, name, where(spec, "input", pos) if "input" in spec else pos)
    f, per = ac_grid(net, spec, pos, src)
    d.ac_input = src.name
    d.ac_probes = ac_outputs(net, spec, pos)
    if per is None:   # N total, log-spaced: the decade count that puts them on ngspice's grid
        decades = math.log10(f[-1] / f[0]) if f.size > 1 else 1.0
        per = max(1, round((f.size - 1) / decades)) if decades > 0 else 1
    d.ac_line = [f"* ac: input {src.name} (AC 1), {per} points per decade",
                 f".ac dec {per} {num(f[0])} {num(f[-1])}"]
